"""The commands behind sw/dev: the test suite, benchmarks and synthesis resource counts."""
