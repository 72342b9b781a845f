# Two commands for users: `make demo` and `make test`. Needs only python3 and make.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
OUT    ?= out

.PHONY: demo test bench clean install dev mutation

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
	@echo "outputs: $(OUT)/platform-3dof/ (design.json, mask.gds/.oas/.dxf/.svg/.lyp, manifest.json, preview.png, validation.png, search.png, modes.png, function.png, motion.gif, report.html)"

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

# Mutation testing (docs/testing.md): mutmut mutates the check functions and promises below, and each
# mutant runs the fast test files that cover them ([tool.mutmut] in pyproject.toml); about 40 min on 2
# cores. Not part of `make test`. MUTANTS=... runs a subset (mutmut's fnmatch patterns of mutant names).
MUTANTS ?= memsyn_cli.checks.x_check__mutmut_* \
	memsyn_cli.layout.drc.x_rules_for__mutmut_* memsyn_cli.layout.drc.x_silicon_rules__mutmut_* \
	memsyn_cli.layout.drc.x__acute__mutmut_* memsyn_cli.layout.drc.x_checks__mutmut_* \
	memsyn_cli.hinges.substitute.x_checks__mutmut_* memsyn_cli.hinges.substitute.x_required_rotation__mutmut_* \
	memsyn_cli.hinges.substitute.x__features_within_process__mutmut_* \
	memsyn_cli.layout.build.x__clearance__mutmut_* memsyn_cli.layout.build.x__min_line__mutmut_* \
	memsyn_cli.layout.build.x_validity__mutmut_* memsyn_cli.batch.x_junit_xml__mutmut_* \
	memsyn_cli.export.files.x__write_folder__mutmut_* memsyn_cli.sweep.x_report__mutmut_* \
	memsyn_cli.sweep.x__feasible__mutmut_*

$(VENV)/.installed-mutation: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[dev,mutation]'
	touch $@ $(VENV)/.installed $(VENV)/.installed-dev

mutation: $(VENV)/.installed-mutation
	rm -rf build/mutants
	$(BIN)/python -m mutmut run $(foreach m,$(MUTANTS),'$(m)')
	@$(BIN)/python -m mutmut results --all true | awk -F': ' '$$2 != "not checked" {n[$$2]++; t++} \
	  END {printf "mutants run: %d;", t; for (s in n) printf " %s %d;", s, n[s]; print ""}'
	@echo "survivors (mutmut show NAME for the diff):"; $(BIN)/python -m mutmut results

clean:
	rm -rf $(OUT) .pytest_cache
