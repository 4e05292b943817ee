# transport plugin
