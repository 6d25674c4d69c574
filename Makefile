# crossblock: `make` builds the library and the CLI; `make test` runs every test; `make demo`
# runs the CLI on a built-in example. Nothing but a C++17 compiler is needed to build;
# the tests use doctest (Debian: doctest-dev), installed here when missing. The Fortran
# tests use gfortran (FC); without it they are skipped, with a message.

CXX      ?= g++
CC       ?= gcc
# make's built-in FC is f77: take gfortran unless FC was given.
ifeq ($(origin FC),default)
FC       := gfortran
endif
CXXFLAGS ?= -O2 -g
CFLAGS   ?= -O2 -g
FFLAGS   ?= -O2 -g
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
UNIT_OBJ := $(UNIT_SRC:%.cpp=$(BUILD)/obj/%.o)
CAPI_C   := $(BUILD)/tests/c_api
ZERO     := $(BUILD)/tests/zero_alloc
REPLAY   := $(BUILD)/tests/fuzz_replay
REPLAY_PIPELINE := $(BUILD)/tests/fuzz_replay_pipeline
REPLAY_SURFACE := $(BUILD)/tests/fuzz_replay_surface
README_C := $(BUILD)/tests/readme_example
DOCTEST  := $(firstword $(wildcard /usr/include/doctest/doctest.h /usr/local/include/doctest/doctest.h))
EXAMPLE_C := $(BUILD)/examples/decompose_c
EXAMPLE_F := $(BUILD)/examples/decompose_f
SURFACES  := $(BUILD)/examples/make_surfaces
# The analytic surfaces committed in examples/geometries (make surfaces writes them again).
SURFACE_FILES := sphere_octant.obj hemisphere.off wine_bottle_quarter.obj ellipsoid_quarter.off cube.obj saddle.obj

# Fortran (gfortran: -J names the folder of .mod files). The module must compile warning-free.
HAVE_FC  := $(shell command -v $(FC) 2>/dev/null)
FDIR     := $(BUILD)/fortran
FMODULE  := $(FDIR)/crossblock.o
FSTD     := -std=f2008 -Wall -Wextra
# A Fortran program links the C++ library with the C++ runtime, and its sanitizers if any.
FLIBS    := $(LIB) -lstdc++ -lm $(filter -fsanitize=%,$(CXXFLAGS))
F_TESTS  := $(FDIR)/test_geometry $(FDIR)/test_errors $(FDIR)/test_memory $(FDIR)/test_results \
            $(FDIR)/test_surface $(FDIR)/error_stop $(FDIR)/readme
FORTRAN  := $(if $(HAVE_FC),$(FMODULE) $(F_TESTS) $(EXAMPLE_F))

.PHONY: all test demo bench fuzz install clean doctest soak check-external surfaces

all: $(LIB) $(CLI)

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) -MMD -MP -c $< -o $@

$(LIB): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(CLI): examples/cli/main.cpp $(LIB)
	$(CXX) $(ALLCXX) $< $(LIB) -o $@

# The analytic-surface generator (examples/geometries/analytic_surfaces.hpp) and its files.
$(SURFACES): examples/geometries/make_surfaces.cpp examples/geometries/analytic_surfaces.hpp
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) $< -o $@
surfaces: $(SURFACES)
	$(SURFACES) examples/geometries $(SURFACE_FILES)

# --- tests -------------------------------------------------------------------------------

doctest:
	@if [ -z "$(DOCTEST)" ]; then \
	  echo "doctest.h not found: installing doctest-dev"; \
	  (apt-get update -qq && apt-get install -y -qq doctest-dev) >/dev/null || \
	  { echo "could not install doctest-dev; install it (Debian: apt-get install doctest-dev)"; exit 1; }; \
	fi

# A test file an object, so that make -j compiles them side by side.
$(UNIT_OBJ): | doctest
$(UNIT): $(UNIT_OBJ) $(LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) $(UNIT_OBJ) $(LIB) -o $@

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

$(REPLAY_PIPELINE): fuzz/replay.cpp fuzz/fuzz_pipeline.cpp fuzz/mesh_contract_check.hpp $(LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) fuzz/replay.cpp fuzz/fuzz_pipeline.cpp $(LIB) -o $@

$(REPLAY_SURFACE): fuzz/replay.cpp fuzz/fuzz_surface.cpp $(LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) fuzz/replay.cpp fuzz/fuzz_surface.cpp $(LIB) -o $@

# The examples: C99 like the header; run by tests/install/run_examples.sh.
$(EXAMPLE_C): examples/c/decompose.c include/crossblock.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -pedantic -Wall -Wextra -Werror $(CFLAGS) -Iinclude -c $< -o $@.o
	$(CXX) $(CXXFLAGS) $@.o $(LIB) -o $@

# The Fortran module (include/crossblock.f90) and the programs that use it.
$(FMODULE): include/crossblock.f90
	@mkdir -p $(FDIR)
	$(FC) $(FSTD) -Werror $(FFLAGS) -J$(FDIR) -c $< -o $@

$(FDIR)/checks.o: tests/fortran/checks.f90
	@mkdir -p $(FDIR)
	$(FC) $(FSTD) $(FFLAGS) -J$(FDIR) -c $< -o $@

$(FDIR)/test_%: tests/fortran/test_%.f90 $(FDIR)/checks.o $(FMODULE) $(LIB)
	$(FC) $(FSTD) -Wno-compare-reals $(FFLAGS) -J$(FDIR) $< $(FDIR)/checks.o $(FMODULE) $(FLIBS) -o $@

$(FDIR)/error_stop $(FDIR)/readme: $(FDIR)/%: tests/fortran/%.f90 $(FMODULE) $(LIB)
	$(FC) $(FSTD) $(FFLAGS) -J$(FDIR) $< $(FMODULE) $(FLIBS) -o $@

$(EXAMPLE_F): examples/fortran/decompose.f90 $(FMODULE) $(LIB)
	@mkdir -p $(dir $@)
	$(FC) $(FSTD) -Werror $(FFLAGS) -J$(FDIR) $< $(FMODULE) $(FLIBS) -o $@

test: $(UNIT) $(CAPI_C) $(ZERO) $(REPLAY) $(REPLAY_PIPELINE) $(REPLAY_SURFACE) $(README_C) $(CLI) $(EXAMPLE_C) $(SURFACES) $(FORTRAN)
	$(UNIT)
	$(CAPI_C) examples/geometries
	$(ZERO) examples/geometries
	$(REPLAY) fuzz/corpus fuzz/regressions
	$(REPLAY_PIPELINE) fuzz/corpus_pipeline fuzz/regressions
	$(REPLAY_SURFACE) fuzz/corpus_surface fuzz/regressions
	$(README_C) | grep -q '"status": "ok"' && echo "readme_example: 1 passed, 0 failed"
	sh tests/cli/cli_test.sh $(CLI)
	@mkdir -p $(BUILD)/surfaces && $(SURFACES) $(BUILD)/surfaces >/dev/null
	sh tests/cli/surface_cli_test.sh $(CLI) $(BUILD)/surfaces
ifneq ($(HAVE_FC),)
	CC="$(CC)" FC="$(FC)" sh tests/fortran/check_bindings.sh include/crossblock.h include/crossblock.f90
	CC="$(CC)" FC="$(FC)" sh tests/fortran/check_bindings.sh --selftest
	$(FDIR)/test_geometry examples/geometries
	$(FDIR)/test_errors examples/geometries
	$(FDIR)/test_memory
	$(FDIR)/test_results examples/geometries
	$(FDIR)/test_surface examples/geometries
	sh tests/fortran/error_stop.sh $(FDIR)/error_stop
	$(FDIR)/readme | grep -q '"status": "ok"' && echo "fortran_readme: 1 passed, 0 failed"
	sh tests/install/run_examples.sh $(EXAMPLE_C) $(EXAMPLE_F)
else
	sh tests/install/run_examples.sh $(EXAMPLE_C)
	@echo "fortran: SKIPPED, no Fortran compiler '$(FC)' (Debian: apt-get install gfortran)"
endif

# --- benchmarks (print figures; never part of the tests) ----------------------------------

BENCH_SRC := $(sort $(wildcard bench/*.cpp))
BENCH     := $(BENCH_SRC:bench/%.cpp=$(BUILD)/bench/%)
$(BUILD)/bench/%: bench/%.cpp $(LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(ALLCXX) -DNDEBUG $< $(LIB) -o $@
bench: $(BENCH)
	@for b in $(BENCH); do echo "== $$b"; $$b; done

# --- long campaigns (run and reported by hand; make test runs a fixed slice) ---------------

# The mesh contract (design §10) over 2,000 domains of the adversarial generator, the first
# generator's 300 and every aerofoil case: the counts by class of failure.
# CB_SOAK_DOMAINS=N changes the 2,000.
soak: $(UNIT)
	$(UNIT) -tc='mesh contract: soak' --no-skip

# Outside tools over the examples' outputs: gmsh -check on every MSH file, and meshio where
# installed. Not part of make test: the library and its tests keep to the standard library.
check-external: $(CLI)
	sh tests/external/check_external.sh $(CLI)

# --- demo --------------------------------------------------------------------------------

DEMO_INPUT := examples/geometries/naca0012.cbg
demo: $(CLI)
	@mkdir -p $(BUILD)/demo
	$(CLI) --svg --msh --vtk --plot3d --report $(BUILD)/demo/naca0012.json -o $(BUILD)/demo $(DEMO_INPUT)
	@echo
	@echo "demo: $(DEMO_INPUT) validated, triangulated, given its cross-field, cut into blocks, given division numbers and meshed"
	@echo "  picture:      $(BUILD)/demo/naca0012.svg (the quad mesh, coloured by block, irregular vertices as dots)"
	@echo "  Gmsh:         $(BUILD)/demo/naca0012.msh (MSH 4.1: the quads, a physical group per block and per loop)"
	@echo "  VTK:          $(BUILD)/demo/naca0012.vtk (legacy VTK: the quads with block id and scaled Jacobian)"
	@echo "  PLOT3D:       $(BUILD)/demo/naca0012.xyz (multiblock, whole, formatted, 2D: a grid per block)"
	@echo "  connectivity: $(BUILD)/demo/naca0012.conn (each grid side's neighbour runs, or its loop)"
	@echo "  report:       $(BUILD)/demo/naca0012.json"
	@echo "  field:   singularities $$(grep -o '"negative": [0-9]*, "positive": [0-9]*' $(BUILD)/demo/naca0012.json), $$(grep -o '"poincare_hopf_ok": [a-z]*' $(BUILD)/demo/naca0012.json)"
	@echo "  layout:  $$(grep -o '"blocks": [0-9]*, "t_junctions": [0-9]*' $(BUILD)/demo/naca0012.json), $$(grep -o '"blocks_valid": [a-z]*' $(BUILD)/demo/naca0012.json)"
	@echo "  divisions: $$(grep -o '"segments": [0-9]*, "status": "[a-z]*", "objective": [0-9.e+-]*' $(BUILD)/demo/naca0012.json), $$(grep -o '"transition_blocks": \[[0-9, ]*\]' $(BUILD)/demo/naca0012.json)"
	@echo "  mesh:    $$(grep -o '"quads": [0-9]*, "vertices": [0-9]*, "irregular_vertices": [0-9]*, "min_scaled_jacobian": [0-9.e+-]*' $(BUILD)/demo/naca0012.json)"

# --- fuzzing (clang, libFuzzer) -------------------------------------------------------------

FUZZ_CXX := clang++
FUZZ_FLAGS := -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Iinclude -Isrc
# The library instrumented a file an object (make -j compiles them side by side), then linked
# with the target and libFuzzer's main.
FUZZ_OBJ := $(LIB_SRC:%.cpp=$(BUILD)/fuzz/obj/%.o)
$(BUILD)/fuzz/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_FLAGS) -MMD -MP -c $< -o $@
fuzz: $(BUILD)/fuzz/fuzz_geometry $(BUILD)/fuzz/fuzz_pipeline $(BUILD)/fuzz/fuzz_surface
$(BUILD)/fuzz/fuzz_geometry: fuzz/fuzz_geometry.cpp $(FUZZ_OBJ)
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_FLAGS) fuzz/fuzz_geometry.cpp $(FUZZ_OBJ) -o $@
	@echo "run: $@ -dict=fuzz/geometry.dict fuzz/corpus"
$(BUILD)/fuzz/fuzz_pipeline: fuzz/fuzz_pipeline.cpp fuzz/mesh_contract_check.hpp $(FUZZ_OBJ)
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_FLAGS) fuzz/fuzz_pipeline.cpp $(FUZZ_OBJ) -o $@
	@echo "run: $@ -timeout=30 -max_len=512 fuzz/corpus_pipeline"
$(BUILD)/fuzz/fuzz_surface: fuzz/fuzz_surface.cpp $(FUZZ_OBJ)
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_FLAGS) fuzz/fuzz_surface.cpp $(FUZZ_OBJ) -o $@
	@echo "run: $@ -dict=fuzz/surface.dict -max_len=4096 -timeout=10 fuzz/corpus_surface"

# --- install -----------------------------------------------------------------------------

install: $(LIB) $(CLI)
	install -d $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/bin \
	  $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/lib/cmake/crossblock
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/crossblock.h include/crossblock.f90 $(DESTDIR)$(PREFIX)/include/
	install -m 755 $(CLI) $(DESTDIR)$(PREFIX)/bin/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|0.1.0|g' cmake/crossblock.pc.in \
	  > $(DESTDIR)$(PREFIX)/lib/pkgconfig/crossblock.pc
	install -m 644 cmake/crossblockConfig.cmake $(DESTDIR)$(PREFIX)/lib/cmake/crossblock/
	@echo "installed in $(PREFIX); from Fortran, compile $(PREFIX)/include/crossblock.f90 with your compiler"

clean:
	rm -rf $(BUILD)

-include $(LIB_OBJ:.o=.d) $(UNIT_OBJ:.o=.d) $(FUZZ_OBJ:.o=.d)
