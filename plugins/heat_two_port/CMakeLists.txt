# heat_two_port plugin: the heat rod with flux inputs and temperature outputs at both ends (m = q = 2).
pdeode_add_plugin(NAME heat_two_port SOURCES heat_two_port.cpp)
