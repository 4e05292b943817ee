# plugin_abi tests
