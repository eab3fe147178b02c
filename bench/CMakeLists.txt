# Benchmarks (Google Benchmark) — see docs/benchmarks.md
