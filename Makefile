# facerender: `make demo` and `make test` set everything up on a fresh machine.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: setup demo test bench browser node clean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[test]'
	touch $(STAMP)

# Debian's chromium for the editor's end-to-end test (Playwright drives it with
# executable_path; Playwright's own browser download does not work here).
browser:
	@command -v chromium >/dev/null 2>&1 || { \
	  echo "installing Debian's chromium for the browser tests"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) \
	  || echo "warning: could not install chromium; the browser test will be skipped"; }

# Node.js, three.js (the editor's page: `facerender edit` needs it) and the Khronos
# glTF-Validator (the glTF export tests), pinned in package.json, into node_modules/.
NODE_STAMP := node_modules/.installed

node: $(NODE_STAMP)

$(NODE_STAMP): package.json
	@command -v npm >/dev/null 2>&1 || { \
	  echo "installing Debian's nodejs and npm for three.js and the glTF validator"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs npm >/dev/null; }
	npm install --no-audit --no-fund --silent
	touch $(NODE_STAMP)

demo: setup
	$(BIN)/facerender render data/scripts/demo.scr --out out/demo --preset preview

# Two processes (pytest-xdist), a test file each at a time: the files' module fixtures (an
# export, a stimulus set, a cluster) are built once. On two cores one process took 918 s, two 665 s.
test: setup browser node
	$(BIN)/python -m pytest -q -n auto --maxprocesses 4 --dist loadfile

# The Cycles comparison (bench/bench_cycles.py) runs Blender's bpy 4.5 in its own venv: bpy
# pins numpy < 2, which our colour-science does not take. pyoidn: the bench's denoised rows.
CYCLES := .venv-cycles
$(CYCLES)/.installed:
	test -x $(CYCLES)/bin/python || $(PY) -m venv $(CYCLES)
	$(CYCLES)/bin/python -m pip install --quiet 'bpy>=4.5,<4.6'
	touch $@

bench: setup $(CYCLES)/.installed
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[bench]'
	$(BIN)/python -m bench

clean:
	rm -rf out build *.egg-info node_modules
