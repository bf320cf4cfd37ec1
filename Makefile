# The quick start: `make run` plans a bundled sample trip, `make test` runs
# the whole test suite. Both first make sure CMake and libclang are there
# (scripts/prereqs.sh): HiGHS is built from C++ source on the first build.
# `make test` also installs Valhalla for the routing-engine tests.

TRIP ?= sample-trips/work-week.toml
TOOLS := $(CURDIR)/.tools
# When the prerequisites came from PyPI (no root), use them.
ENV := if [ -x "$(TOOLS)/bin/cmake" ]; then export PATH="$(TOOLS)/bin:$$PATH"; \
	export LIBCLANG_PATH="$$($(TOOLS)/bin/python -c 'import clang,os;print(os.path.join(os.path.dirname(clang.__file__),"native"))')"; fi;

.PHONY: run test prereqs valhalla check bench experiments

prereqs:
	@scripts/prereqs.sh

# The routing-engine tests run a local Valhalla from the pyvalhalla wheel
# (CPython >= 3.12, PyPI) in .tools/valhalla. Without it they are skipped
# with a loud message, except under CI=true, where this step fails.
valhalla:
	@scripts/valhalla.sh install || { [ "$${CI:-}" != true ] && \
	  echo "warning: Valhalla could not be installed: the routing-engine tests will be skipped" >&2; }

run: prereqs
	@$(ENV) cargo run --quiet -- solve $(TRIP)

test: prereqs valhalla
	@$(ENV) cargo test

check: prereqs
	@$(ENV) cargo clippy --all-targets -- -D warnings && cargo fmt --check

bench: prereqs
	@$(ENV) cargo bench --bench eval

# The paper's experiments from the code as it is (hours; resumable, see the
# script): every folder under docs/experiments/ and docs/experiments.md's tables.
experiments: prereqs
	@$(ENV) scripts/experiments.sh
