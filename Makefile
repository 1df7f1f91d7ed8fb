# The two set-up commands of the README:
#   make demo   installs what is missing, builds, and runs hexmatch on the bundled examples
#   make test   installs what is missing, builds, and runs the whole test suite (release, then
#               debug with AddressSanitizer + UndefinedBehaviorSanitizer, then a short run of
#               every libFuzzer target)
#   make fuzz   the libFuzzer targets for longer, with random seeds (FUZZ_SECONDS each, 600)
BUILD      ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
JOBS       ?= $(shell nproc)
# CI=true turns compiler warnings into errors.
WERROR     := $(if $(filter true,$(CI)),ON,OFF)

.PHONY: all deps configure build demo test test-release test-sanitize fuzz-build test-fuzz fuzz bench figures format clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DHEXDUAL_WERROR=$(WERROR)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	@scripts/demo.sh

test: test-release test-sanitize test-fuzz

test-release: build
	ctest --test-dir $(BUILD) -j$(JOBS) --output-on-failure

test-sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DHEXDUAL_SANITIZE=ON \
	  -DHEXDUAL_BUILD_BENCH=OFF -DHEXDUAL_WERROR=$(WERROR)
	cmake --build $(ASAN_BUILD) -j$(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_BUILD) -j$(JOBS) --output-on-failure

# libFuzzer needs clang; the libraries are built again, instrumented, in $(FUZZ_BUILD).
fuzz-build: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DHEXDUAL_FUZZ=ON -DHEXDUAL_BUILD_TESTS=OFF -DHEXDUAL_BUILD_BENCH=OFF \
	  -DHEXDUAL_WERROR=$(WERROR)
	cmake --build $(FUZZ_BUILD) -j$(JOBS)

# The smoke run: seed 1, a fixed number of inputs per target, ~30 s each (nearly repeatable: see run.sh).
test-fuzz: fuzz-build
	tests/fuzz/run.sh $(FUZZ_BUILD)

FUZZ_SECONDS ?= 600
fuzz: fuzz-build
	tests/fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

bench: build
	@bench/run.sh $(BUILD)

# The README's pictures, rendered by the plugin (pvbatch needs an X display: Xvfb if none).
figures: build
	$(if $(DISPLAY),,xvfb-run -a -s "-screen 0 1280x1024x24") pvbatch plugin/figures.py \
	  $(BUILD)/lib/paraview-5.11/plugins/HexMatch/HexMatch.so \
	  $(BUILD)/libhexdual/tools/hexmatch/hexmatch resources resources/figures
	rm -rf resources/figures/.work

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
