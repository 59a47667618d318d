#!/usr/bin/python3
"""The vision deck tilt and pad height against the truth at their stamps, per scenario: the RMS of
the measurement error, the RMS of the true motion about its mean, and their correlation. Input:
the CSV of deckland_deck_prediction_eval --observations FILE.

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
