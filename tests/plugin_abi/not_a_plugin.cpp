// A shared library that is no pdeode plugin (as a stray libfoo.so in a plugin folder would be).
extern "C" int not_a_plugin_answer() { return 42; }
