# beam plugin: the Kelvin-Voigt Euler-Bernoulli cantilever with a tip force (a fourth-order operator).
pdeode_add_plugin(NAME beam SOURCES beam.cpp)
