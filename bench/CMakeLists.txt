# Benchmarks: Google Benchmark micro-benchmarks and whole-scenario runs (kicklab bench ...).
