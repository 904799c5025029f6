# A small suite for tests/tools/bench_shards_test.sh: 4 runs, sharded 3 ways (2, 1 and 1 runs:
# uneven, so the merge interleaves) and merged.
name: shards
description: Two short voyages, 2 seeds each, filters and smoothers with the bound.
scenarios: [paper_turn, harbour]
estimators: [ins, gnss, eskf, rts, window, batch]
seeds: 2
bound: true
