// The doctest runner of the unit tests: every tests/test_*.cpp is linked into one binary.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
