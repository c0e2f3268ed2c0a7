# Two commands for a newcomer: `make run` and `make test` (see README.md).
JOBS ?= 2
CASE ?= cases/deng2011.yaml
OUT  ?= runs/$(basename $(notdir $(CASE)))

.PHONY: deps build run test test-long test-asan fuzz bench clean
deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

run: build
	./build/release/hfdem run $(CASE) --out $(OUT) --force
	./build/release/hfdem plot $(OUT)
	@echo "results are in $(OUT)/ (figures in $(OUT)/figures/)"

test: build
	ctest --preset default

test-long: build
	ctest --preset long

test-asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	ctest --preset asan

# libFuzzer on the case loader (clang, ASan + UBSan; see README "Fuzzing").
# New inputs go to build/fuzz/corpus, crashes to build/fuzz/artifacts/.
FUZZ_TIME ?= 60
fuzz:
	@bash scripts/install-fuzz-deps.sh
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz -j $(JOBS)
	@mkdir -p build/fuzz/corpus build/fuzz/artifacts
	./build/fuzz/fuzz_case_loader build/fuzz/corpus cases tests/cli/malformed fuzz/seeds -dict=fuzz/case.dict \
	  -max_total_time=$(FUZZ_TIME) -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	  -artifact_prefix=build/fuzz/artifacts/

bench: build
	./build/release/hfdem bench --nx 100 --ny 100 --threads 1 --steps 2000

clean:
	rm -rf build
