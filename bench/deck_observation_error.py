#!/usr/bin/python3
"""The vision deck tilt and pad height against the truth at their stamps, per scenario: the RMS of
the measurement error, the RMS of the true motion about its mean, and their correlation. Input:
the CSV of deckland_deck_prediction_eval --observations FILE. With its tags_used and quad_height_m
columns, a second table splits the tilt error by the vehicle's height above the deck.

  bench/deck_observation_error.py FILE
"""
import csv, sys, numpy as np
rows = list(csv.DictReader(open(sys.argv[1])))
print('| scenario | axis | observations | RMS error | RMS of the true motion | correlation measured-true |')
print('|---|---|---|---|---|---|')
for sc in dict.fromkeys(r['scenario'] for r in rows):
    R = [r for r in rows if r['scenario'] == sc]
    f = lambda k: np.array([float(r[k]) for r in R])
    for ax in ['roll', 'pitch']:
        m, t = f(ax + '_deg'), f('true_' + ax + '_deg')
        e = m - t
        print('| %s | %s | %d | %.2f deg | %.2f deg | %.2f |' % (sc.split('/')[-1], ax, len(m), np.sqrt((e ** 2).mean()), t.std(), np.corrcoef(m, t)[0, 1]))
    z = f('pad_z_m') - f('true_deck_z_m')
    print('| %s | pad height | %d | %.2f cm | %.2f cm | %.2f |' % (sc.split('/')[-1], len(z), 100 * np.sqrt(((z - z.mean()) ** 2).mean()), 100 * f('true_deck_z_m').std(), np.corrcoef(f('pad_z_m'), f('true_deck_z_m'))[0, 1]))

# By the vehicle's true height above the deck (from the CSV's quad_height_m, when written): which
# tags the camera sees, and how far, sets the tilt's error.
if rows and 'quad_height_m' in rows[0]:
    print()
    print('| scenario | height above the deck [m] | observations | tags used (mean) | roll RMS error | pitch RMS error |')
    print('|---|---|---|---|---|---|')
    bands = [(0.0, 0.4), (0.4, 0.6), (0.6, 1.0), (1.0, 1.5), (1.5, 2.5), (2.5, 1e9)]
    for sc in dict.fromkeys(r['scenario'] for r in rows):
        R = [r for r in rows if r['scenario'] == sc]
        f = lambda k: np.array([float(r[k]) for r in R])
        h, n = f('quad_height_m'), f('tags_used')
        er, ep = f('roll_deg') - f('true_roll_deg'), f('pitch_deg') - f('true_pitch_deg')
        for lo, hi in bands:
            w = (h >= lo) & (h < hi)
            if not w.any():
                continue
            band = '%.1f-%.1f' % (lo, hi) if hi < 1e9 else 'over %.1f' % lo
            print('| %s | %s | %d | %.1f | %.2f deg | %.2f deg |' % (sc.split('/')[-1], band, w.sum(), n[w].mean(), np.sqrt((er[w] ** 2).mean()), np.sqrt((ep[w] ** 2).mean())))
