# damped_wave plugin
