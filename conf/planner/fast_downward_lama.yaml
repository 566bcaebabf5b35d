# Fast Downward's lama-first: satisficing (plans are not always cheapest) but fast on big
# tables, where the thesis's optimal astar(blind()) takes seconds.
defaults:
  - fast_downward
  - _self_

search: lama-first
