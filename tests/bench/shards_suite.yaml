# A small suite for tests/tools/bench_shards_test.sh: 8 runs, sharded 4 ways and merged.
name: shards
description: Two short voyages, 4 seeds each, filters and smoothers with the bound.
scenarios: [paper_turn, harbour]
estimators: [ins, gnss, eskf, rts, window, batch]
seeds: 4
bound: true
