"""Benchmarks and load tools: measure the figures; production code never imports these."""
