# Two commands for a newcomer: `make run` and `make test` (see README.md).
JOBS ?= 2
CASE ?= cases/uniaxial.yaml
OUT  ?= runs/$(basename $(notdir $(CASE)))

.PHONY: deps build run test test-long test-asan bench clean
deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

run: build
	./build/release/hfdem run $(CASE) --out $(OUT) --force
	@echo "results are in $(OUT)/"

test: build
	ctest --preset default

test-long: build
	ctest --preset long

test-asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	ctest --preset asan

bench: build
	./build/release/hfdem bench --nx 100 --ny 100 --threads 1 --steps 2000

clean:
	rm -rf build
