# Thin wrappers over the CMake presets (CMakePresets.json). The README's two commands:
#   make demo   installs what is missing, builds, and runs the bundled case
#   make test   installs what is missing, builds, and runs the whole test suite
# With CI set in the environment, `make test` builds with -Werror (preset "ci").
PRESET ?= $(if $(CI),ci,release)
JOBS ?= $(shell nproc)
CASE ?= cases/square-hole/domain.json
OUT ?= out/square-hole

.PHONY: deps build demo test test-asan format format-check clean

deps:
	@./.ci/install-deps

build: deps
	cmake --preset $(PRESET)
	cmake --build --preset $(PRESET) -j $(JOBS)

demo: build
	@mkdir -p $(OUT)
	build/$(PRESET)/app/aftmesh mesh $(CASE) -o $(OUT)/mesh.mesh
	build/$(PRESET)/app/aftmesh quality $(OUT)/mesh.mesh | tee $(OUT)/quality.txt
	build/$(PRESET)/app/aftmesh plot $(OUT)/mesh.mesh -o $(OUT)/mesh.png --title "$(CASE)"
	@echo
	@echo "demo: mesh in $(OUT)/mesh.mesh, quality report in $(OUT)/quality.txt, picture in $(OUT)/mesh.png"

test: build
	ctest --preset $(PRESET)

test-asan: deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan

SOURCES = $(shell git ls-files '*.cpp' '*.hpp')
format:
	clang-format -i $(SOURCES)
format-check:
	clang-format --dry-run -Werror $(SOURCES)

clean:
	rm -rf build out
