# The paper's touchdown law, for comparison: every key not given here keeps its default
# (config/landing.yaml), the final descent starts at once (eq. (5)) instead of in a predicted
# calm window of the deck, and the range is filtered as the paper does (relative height, eq. (2)).
# docs/results.md compares the two on the same seeds:
#   deckland_sim --landing-config config/landing_paper.yaml --scenario config/scenarios/rough.yaml ...
landing:
  touchdown_timing: immediate
  landing_height_m: 0.35         # the paper's descent starts here, as in every campaign of docs/results.md; written out so that a change of the default cannot move this baseline
latency:
  compensation: false            # the paper's range filter (eq. (2) on the relative height), as in every paper's-law campaign of docs/results.md; written out for the same reason
