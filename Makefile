# fapmuscle: `make demo` runs the main job, `make test` runs every test. Both set up first.
PY       := /usr/bin/python3
BUILD    := build
JOBS     ?= 2
CMAKE_FLAGS := -DPython_EXECUTABLE=$(PY) -DCMAKE_BUILD_TYPE=Release
# Scripts outside the package import it (and the sample-scene helpers) from here; the tests say
# the same in pytest.ini and blender_tests/run.py.
PYPATH   := PYTHONPATH=$(CURDIR)/addon:$(CURDIR)/sample_scenes

.PHONY: setup build test test-native test-python test-blender test-sanitize test-fuzz bench demo zip clean format

setup:
	@scripts/setup.sh

build: setup
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null
	cmake --build $(BUILD) -j$(JOBS)

test: build test-native test-python test-blender test-sanitize test-fuzz
	@echo "make test: all suites passed"

test-native:
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

test-python:
	$(PY) -m pytest -q tests/python

test-blender:
	$(PY) blender_tests/run.py

# The core's tests again, under AddressSanitizer and UndefinedBehaviorSanitizer.
test-sanitize:
	cmake -S . -B $(BUILD)-asan -DFAPMUSCLE_SANITIZE=ON -DFAPMUSCLE_PYTHON=OFF -DFAPMUSCLE_BENCH=OFF \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	cmake --build $(BUILD)-asan -j$(JOBS)
	cd $(BUILD)-asan && ctest --output-on-failure -j$(JOBS)

# The decoder's libFuzzer target, for a bounded time.
test-fuzz:
	cmake -S . -B $(BUILD)-fuzz -DCMAKE_CXX_COMPILER=clang++ -DFAPMUSCLE_FUZZ=ON -DFAPMUSCLE_PYTHON=OFF \
	  -DFAPMUSCLE_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	cmake --build $(BUILD)-fuzz -j$(JOBS) --target fap_decode_fuzz
	native/fuzz/run_fuzz.sh $(BUILD)-fuzz/fap_decode_fuzz

bench: build
	$(BUILD)/fap_decode_bench
	$(PYPATH) $(PY) native/bench/fap_decode_vs_python.py
	$(PYPATH) $(PY) native/bench/frame_bench_heads.py $(BUILD)/bench_heads 10000 100000
	FAPMUSCLE_BENCH_HEADS=$(BUILD)/bench_heads $(BUILD)/frame_bench
	$(BUILD)/skin_bench
	$(BUILD)/factor_bench
	$(BUILD)/bake_bench
	$(PY) native/bench/frame_vs_numpy.py 10000
	$(PYPATH) $(PY) native/bench/preview_drag.py 200000
	bin/fapmuscle realism --identities 8
	env -u PYENV_VERSION -u PYTHONHOME PYTHONPATH=addon blender -b --factory-startup --python-exit-code 1 \
	  --python native/bench/long_take_in_blender.py -- 100000 10 | grep BENCH

demo: build
	bin/fapmuscle demo --out out

zip: build
	$(PY) scripts/make_zip.py

format:
	clang-format -i native/*/*.cpp native/*/*.h

clean:
	rm -rf $(BUILD) $(BUILD)-asan $(BUILD)-fuzz addon/fapmuscle/_core*.so out
