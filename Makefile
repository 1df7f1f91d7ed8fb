# The two set-up commands of the README:
#   make demo   installs what is missing, builds, and runs hexmatch on the bundled examples
#   make test   installs what is missing, builds, and runs the whole test suite (release, then
#               debug with AddressSanitizer + UndefinedBehaviorSanitizer)
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= $(shell nproc)
# CI=true turns compiler warnings into errors.
WERROR     := $(if $(filter true,$(CI)),ON,OFF)

.PHONY: all deps configure build demo test test-release test-sanitize bench format clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DHEXDUAL_WERROR=$(WERROR)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	@scripts/demo.sh

test: test-release test-sanitize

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

bench: build
	@bench/run.sh $(BUILD)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
