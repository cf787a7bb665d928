"""Figures of examples/diagnosis/phase-evaluate.sh (docs/diagnosis.md §11, "Demagnetisation and the
shorted phase"). Usage: python3 examples/diagnosis/phase-summary.py OUT_DIR [OUT_DIR ...]"""
import json, os, sys

ONSET = 20.0  # s, the fault onset of the envelope scenarios
for d in sys.argv[1:]:
    print(d)
    for name in ['demagnetization', 'winding-short-a', 'winding-short-b', 'winding-short-c']:
        p = os.path.join(d, name + '.json')
        if not os.path.exists(p):
            continue
        j = json.load(open(p))
        runs = j['runs']
        iso = j.get('runs_isolated', {})
        cm = j['confusion_matrix']
        line = f"  {name}: runs {runs}"
        if iso:
            line += ' | runs isolated (any / at end): ' + ', '.join(
                f"{m} {v['runs']}/{v['runs_at_end']}" for m, v in iso.items() if v['runs'])
            for m in ('winding_short', 'demagnetization'):
                if iso.get(m, {}).get('runs'):
                    line += f" | {m} first median {iso[m].get('first_isolated_median_s', 0) - ONSET:.2f} s after onset"
        if name == 'demagnetization':
            row = cm['healthy']
            line += ' | windows: ' + ', '.join(f"{k} {v}" for k, v in row.items() if v)
        else:
            dd = j['detection_delay']['winding_short']
            sev = j['severity']['winding_short']
            row = cm['winding_short']
            line += (f" | onsets {dd['onsets']} missed {dd['missed']}, delay mean {dd['all'].get('mean_s', float('nan')):.2f}"
                     f" max {dd['all'].get('max_s', float('nan')):.2f} s | RMSE mild {sev['rmse_mild_pct_fs']} mod {sev['rmse_moderate_severe_pct_fs']} % FS"
                     f" | isolation {j['isolation']['correct_windows']}/{j['isolation']['detected_windows']}"
                     f" | windows: " + ', '.join(f"{k} {v}" for k, v in row.items() if v)
                     + f" | false alarms before onset {j['false_alarms']['any_mode_in_healthy_time']['count']}")
            if 'shorted_phase' in j:
                sp = j['shorted_phase']
                line += (f" | phase correct {sp['correct_windows']} wrong {sp['wrong_windows']}"
                         f" not identifiable {sp['not_identifiable_windows']}")
        print(line)
