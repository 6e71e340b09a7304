// The same include root sees core's own headers: the control for upward_include.cpp.
#include "core/text.h"

int main() { return 0; }
