# The two commands of the README, plus conveniences. Each target installs what is missing
# (scripts/install_deps.sh does nothing when all is there) and builds before it runs.
PRESET ?= release
BUILD  := build/$(PRESET)
DETFRAC := $(BUILD)/apps/detfrac
CASE ?= cases/chao_2in.toml
OUT  ?= out/$(basename $(notdir $(CASE)))

.PHONY: deps build run test test-asan chao clean docs

deps:
	@bash scripts/install_deps.sh

build: deps
	@cmake --preset $(PRESET) >/dev/null
	@cmake --build --preset $(PRESET)

run: build
	@$(DETFRAC) run $(CASE) --out $(OUT)
	@echo "results: $(abspath $(OUT))  (open particles.pvd in ParaView; pictures *.png)"

# Unit tests in parallel; the verification runs one at a time, each using both cores through OpenMP
# (two OpenMP runs on two cores would oversubscribe them and slow both several-fold).
test: build
	@ctest --test-dir $(BUILD) --output-on-failure -L unit -j2
	@ctest --test-dir $(BUILD) --output-on-failure -L 'verification|regression' -j1

test-asan:
	@$(MAKE) test PRESET=asan

chao: build
	@for c in 1 2 3; do $(DETFRAC) run cases/chao_$${c}in.toml --out out/chao_$${c}in || exit $$?; done

docs: build
	@$(DETFRAC) deck-doc > docs/deck.md

clean:
	rm -rf build out
