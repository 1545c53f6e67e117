# Benchmarks are added per component below.
