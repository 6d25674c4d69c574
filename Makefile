# crossblock: `make` builds the library and the CLI; `make test` runs every test; `make demo`
# runs the CLI on a built-in example. Nothing but a C++17 compiler is needed to build;
# the tests use doctest (Debian: doctest-dev), installed here when missing.

CXX      ?= g++
CC       ?= gcc
FC       ?= gfortran
CXXFLAGS ?= -O2 -g
CFLAGS   ?= -O2 -g
WARN     := -Wall -Wextra -Wpedantic
ALLCXX   := -std=c++17 $(WARN) $(CXXFLAGS) -Iinclude -Isrc
PREFIX   ?= /usr/local
BUILD    ?= build

LIB_SRC  := $(sort $(wildcard src/*.cpp src/*/*.cpp))
LIB_OBJ  := $(LIB_SRC:%.cpp=$(BUILD)/obj/%.o)
LIB      := $(BUILD)/libcrossblock.a
CLI      := $(BUILD)/crossblock
UNIT_SRC := $(sort $(wildcard tests/*.cpp))
UNIT     := $(BUILD)/tests/unit
CAPI_C   := $(BUILD)/tests/c_api
ZERO     := $(BUILD)/tests/zero_alloc
REPLAY   := $(BUILD)/tests/fuzz_replay
README_C := $(BUILD)/tests/readme_example
DOCTEST  := $(firstword $(wildcard /usr/include/doctest/doctest.h /usr/local/include/doctest/doctest.h))

.PHONY: all test demo fuzz install clean doctest

all: $(LIB) $(CLI)

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) -MMD -MP -c $< -o $@

$(LIB): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(CLI): examples/cli/main.cpp $(LIB)
	$(CXX) $(ALLCXX) $< $(LIB) -o $@

# --- tests -------------------------------------------------------------------------------

doctest:
	@if [ -z "$(DOCTEST)" ]; then \
	  echo "doctest.h not found: installing doctest-dev"; \
	  (apt-get update -qq && apt-get install -y -qq doctest-dev) >/dev/null || \
	  { echo "could not install doctest-dev; install it (Debian: apt-get install doctest-dev)"; exit 1; }; \
	fi

$(UNIT): $(UNIT_SRC) $(LIB) | doctest
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) $(UNIT_SRC) $(LIB) -o $@

# The header is compiled as strict C99, then a C program calls the API.
$(CAPI_C): tests/c/c_api.c include/crossblock.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -pedantic -Wall -Wextra -Werror $(CFLAGS) -Iinclude -c tests/c/c_api.c -o $(BUILD)/tests/c_api.o
	$(CXX) $(CXXFLAGS) $(BUILD)/tests/c_api.o $(LIB) -o $@

$(README_C): examples/c/readme.c include/crossblock.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -pedantic -Wall -Wextra -Werror $(CFLAGS) -Iinclude -c $< -o $@.o
	$(CXX) $(CXXFLAGS) $@.o $(LIB) -o $@

$(ZERO): tests/alloc/zero_alloc.cpp $(LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) $< $(LIB) -o $@

$(REPLAY): fuzz/replay.cpp fuzz/fuzz_geometry.cpp $(LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) fuzz/replay.cpp fuzz/fuzz_geometry.cpp $(LIB) -o $@

test: $(UNIT) $(CAPI_C) $(ZERO) $(REPLAY) $(README_C) $(CLI)
	$(UNIT)
	$(CAPI_C) examples/geometries
	$(ZERO) examples/geometries
	$(REPLAY) fuzz/corpus fuzz/regressions
	$(README_C) | grep -q '"status": "ok"' && echo "readme_example: 1 passed, 0 failed"
	sh tests/cli/cli_test.sh $(CLI)

# --- demo --------------------------------------------------------------------------------

DEMO_INPUT := examples/geometries/naca0012.cbg
demo: $(CLI)
	@mkdir -p $(BUILD)/demo
	$(CLI) --until geometry --svg --report $(BUILD)/demo/naca0012.json -o $(BUILD)/demo $(DEMO_INPUT)
	@echo
	@echo "demo: $(DEMO_INPUT) parsed and validated (the stages after geometry are not implemented yet)"
	@echo "  picture: $(BUILD)/demo/naca0012.svg"
	@echo "  report:  $(BUILD)/demo/naca0012.json"

# --- fuzzing (clang, libFuzzer) -------------------------------------------------------------

FUZZ_CXX := clang++
FUZZ_FLAGS := -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Iinclude -Isrc
fuzz: $(BUILD)/fuzz/fuzz_geometry
$(BUILD)/fuzz/fuzz_geometry: fuzz/fuzz_geometry.cpp $(LIB_SRC) $(wildcard src/*/*.hpp)
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_FLAGS) fuzz/fuzz_geometry.cpp $(LIB_SRC) -o $@
	@echo "run: $@ -dict=fuzz/geometry.dict fuzz/corpus"

# --- install -----------------------------------------------------------------------------

install: $(LIB) $(CLI)
	install -d $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/bin \
	  $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/lib/cmake/crossblock
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/crossblock.h $(DESTDIR)$(PREFIX)/include/
	install -m 755 $(CLI) $(DESTDIR)$(PREFIX)/bin/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|0.1.0|g' cmake/crossblock.pc.in \
	  > $(DESTDIR)$(PREFIX)/lib/pkgconfig/crossblock.pc
	install -m 644 cmake/crossblockConfig.cmake $(DESTDIR)$(PREFIX)/lib/cmake/crossblock/

clean:
	rm -rf $(BUILD)

-include $(LIB_OBJ:.o=.d)
