// SPDX-License-Identifier: MIT
// A shared object that is not a tilth plugin: it exports no descriptor.
extern "C" __attribute__((visibility("default"))) int not_a_tilth_plugin() { return 42; }
