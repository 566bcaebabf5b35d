# Fast Downward on Listing 3.1's grounded, per-problem domain (one action per object and
# direction, constant costs) instead of the lifted domain with the (push-cost ?o ?d) function.
defaults:
  - fast_downward
  - _self_

grounded: true
