"""The evaluator binding: the reference metrics and per-episode rows of the three val_seen agents under
both id rules, the drop-in of the official eval script's Evaluation, and errors."""
import json

import pytest

import avln
from conftest import read_json

AGENTS = ['stop', 'shortest', 'random']


@pytest.mark.parametrize('variant', ['mp', 'envdrop'])
@pytest.mark.parametrize('agent', AGENTS)
def test_reference_metrics(data, real_scans, agent, variant):
    reference = data / 'reference' / 'val_seen'
    summary, scores, warnings = avln.evaluate(real_scans, data / 'R2R' / 'R2R_val_seen.json',
                                              reference / ('%s_agent.json.gz' % agent), variant=variant,
                                              per_item=True)
    expected = read_json(reference / ('metrics_%s_%s.json' % (agent, variant)))
    assert set(summary) == set(expected)
    for key, value in expected.items():
        assert summary[key] == pytest.approx(value, abs=1e-9), key
    rows = read_json(reference / ('per_item_%s_%s.json.gz' % (agent, variant)))
    assert scores['instr_id'] == [r['instr_id'] for r in rows]
    columns = {'ne': 'nav_errors', 'oe': 'oracle_errors', 'tl': 'trajectory_lengths', 'sp': 'shortest_path_lengths',
               'steps': 'trajectory_steps', 'ndtw': 'ndtw', 'cls': 'cls'}
    for short, column in columns.items():
        assert scores[column] == pytest.approx([r[short] for r in rows], abs=1e-9), column
    if variant == 'mp':  # 757_3 is not scored under MP's rules (docs/conventions.md 4.2)
        assert len(warnings) == 1 and warnings[0].endswith('ignored 1 unexpected instr_id(s): 757_3')
    else:
        assert warnings == []


def test_official_eval_script_drop_in(data, real_scans):
    """MP's `Evaluation(splits).score(output_file)` -> (summary, scores)."""
    ev = avln.Evaluation([data / 'R2R' / 'R2R_val_seen.json'], scans=real_scans)
    assert len(ev.instr_ids) == 1020
    results_file = data / 'reference' / 'val_seen' / 'random_agent.json.gz'
    summary, scores = ev.score(results_file)
    assert summary['success_rate'] == pytest.approx(0.16470588235294117, abs=1e-12)
    assert len(scores['nav_errors']) == 1020 and ev.warnings
    # The results as Python objects (what an agent holds before writing them) score the same.
    again, _ = ev.score(read_json(results_file))
    assert again == summary
    # Split names resolve as <r2r_dir>/R2R_<name>.json, graphs from the connectivity folder.
    named = avln.Evaluation(['val_seen'], connectivity=data / 'connectivity', r2r_dir=data / 'R2R')
    assert named.score(results_file)[0] == summary


def test_errors_carry_the_one_line_message(data, real_scans):
    results = read_json(data / 'reference' / 'val_seen' / 'stop_agent.json.gz')
    with pytest.raises(avln.Error) as e:
        avln.evaluate(real_scans, data / 'R2R' / 'R2R_val_seen.json', results[:-5])
    assert 'missing' in str(e.value) and '\n' not in str(e.value)
    broken = json.loads(json.dumps(results))
    broken[0]['trajectory'][0][0] = 'nowhere'
    with pytest.raises(avln.Error, match='instr_id %s' % broken[0]['instr_id']):
        avln.evaluate(real_scans, data / 'R2R' / 'R2R_val_seen.json', broken)
    with pytest.raises(avln.Error, match="variant 'spl': unknown variant"):
        avln.evaluate(real_scans, data / 'R2R' / 'R2R_val_seen.json', results, variant='spl')


def test_synthetic_shortest_paths_score_one(world, world_scans):
    split = world[0] / 'R2R' / 'R2R_val_seen.json'
    results = [{'instr_id': e.instr_id, 'trajectory': [[v, 0.0, 0.0] for v in e.path]}
               for e in avln.load_episodes(split)]
    summary = avln.evaluate(world_scans, split, results, variant='envdrop')
    assert summary['success_rate'] == 1 and summary['spl'] == pytest.approx(1)
    assert summary['ndtw'] == pytest.approx(1) and summary['num_scored'] == len(results)


def test_shortest_baseline_is_the_official_file(data, real_scans):
    split = data / 'R2R' / 'R2R_val_seen.json'
    results = avln.run_baseline('shortest', real_scans, split)
    reference = read_json(data / 'reference' / 'val_seen' / 'shortest_agent.json.gz')
    ours = {r['instr_id']: [list(e) for e in r['trajectory']] for r in results}
    assert ours == {r['instr_id']: r['trajectory'] for r in reference}
    summary = avln.evaluate(real_scans, split, results)
    assert summary == pytest.approx(read_json(data / 'reference' / 'val_seen' / 'metrics_shortest_mp.json'))
    with pytest.raises(avln.Error, match='unknown agent'):
        avln.run_baseline('best', real_scans, split)
