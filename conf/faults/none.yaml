# No fault injection (the default): every faults.* level is 0. See tcf/faults.py.
defaults: [base, _self_]
