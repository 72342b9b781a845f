# Two commands for users: `make demo` and `make test`. Needs only python3 and make.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
OUT    ?= out

.PHONY: demo test bench clean install dev

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-dev: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[dev,verify]'
	touch $@ $(VENV)/.installed

install: $(VENV)/.installed
dev: $(VENV)/.installed-dev

demo: $(VENV)/.installed
	$(BIN)/memsyn synth specs/platform_3dof.yaml -o $(OUT)/
	@echo "outputs: $(OUT)/platform-3dof/ (design.json, mask.gds/.oas/.dxf/.svg/.lyp, manifest.json, preview.png, validation.png, report.html)"

# pytest exits 5 when it collects no test: that is a failure of the suite, say so. The test files
# run on every core (pytest-xdist; a file's tests stay together, so its module fixtures are made once).
test: $(VENV)/.installed-dev
	@$(BIN)/python -m pytest -n auto --dist loadfile; rc=$$?; \
	  if [ $$rc -eq 5 ]; then echo "pytest collected no tests"; exit 1; fi; \
	  [ $$rc -eq 0 ] || exit $$rc
	$(BIN)/memsyn synth specs/*.yaml -o $(OUT)/specs -q
	@for d in $(OUT)/specs/*/; do [ -f "$$d/mask.gds" ] || continue; \
	  out=$$($(BIN)/memsyn verify "$$d") || { echo "$$out"; exit 1; }; done; \
	  echo "memsyn verify: every mask in $(OUT)/specs clean in memsyn's DRC and KLayout's, rule by rule"
	$(BIN)/memsyn hinge specs/hinges/*.yaml -o $(OUT)/hinges > /dev/null

$(VENV)/.installed-bench: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[dev,verify,bench]'
	touch $@ $(VENV)/.installed $(VENV)/.installed-dev

bench: $(VENV)/.installed-bench
	$(BIN)/python bench/run.py

clean:
	rm -rf $(OUT) .pytest_cache
