# The two commands of the README:
#   make demo   installs, builds and runs the main job on the built-in twin
#   make test   installs, builds and runs every test
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DSERVOPNEU_WERROR=ON

.PHONY: deps build test demo bench firmware-target format clean

deps:
	bash scripts/install-deps.sh

build: deps
	bash scripts/build-web.sh
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

demo: build
	bash scripts/demo.sh $(BUILD)

bench: build
	bash scripts/bench.sh $(BUILD)

format:
	find firmware plant sim io apps tests bench targets -name '*.[ch]pp' | xargs clang-format -i

clean:
	rm -rf $(BUILD) out
