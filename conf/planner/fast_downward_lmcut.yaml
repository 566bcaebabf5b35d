# Optimal and fast on big tables: A* with LM-cut on the quantifier-free grounded domain
# (LM-cut rejects the conditional effects and axioms of the ADL form of Listing 3.1).
defaults:
  - fast_downward
  - _self_

strips: true
search: astar(lmcut())
