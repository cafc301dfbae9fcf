#!/usr/bin/env python3
"""Compares the GNC summary error bars of one analyze run with the true difference to a reference run
(a finer one): prints per oscillator and plane the value, its bar, |run - reference| and their ratio.
  tools/compare_gnc_bars.py RUN_DIR REFERENCE_DIR   (docs/gnc_summary.md)"""

import json, sys
a = json.load(open(sys.argv[1] + '/results.json'))['gnc_summary']
b = json.load(open(sys.argv[2] + '/results.json'))['gnc_summary']
print('%-10s %-26s %14s %12s %12s %8s' % ('row', 'quantity', 'value', 'bar', '|diff|', 'bar/diff'))
for k, (o, p) in enumerate(zip(a['oscillators'], b['oscillators'])):
    for q, e in [('frequency', 'frequency_error'), ('mass', 'mass_error'), ('mass_height_above_bottom', 'mass_height_error'),
                 ('pendulum_length', 'pendulum_length_error'), ('hinge_height_above_bottom', 'hinge_height_error')]:
        d = abs(o[q] - p[q]); bar = o[e]
        print('%-10s %-26s %14.9g %12s %12.3e %8s' % ('osc%d' % (k + 1), q, o[q], '%.3e' % bar if bar is not None else 'null', d,
              '%.2f' % (bar / d) if bar is not None and d > 0 else '-'))
for o, p in zip(a['planes'], b['planes']):
    for q, e in [('m_0', 'm_0_error'), ('z_0_above_bottom', 'z_0_error'), ('I_0', 'I_0_error')]:
        d = abs(o[q] - p[q]); bar = o[e]
        print('%-10s %-26s %14.9g %12s %12.3e %8s' % ('plane_' + o['plane'], q, o[q], '%.3e' % bar if bar is not None else 'null', d,
              '%.2f' % (bar / d) if bar is not None and d > 0 else '-'))
