# Own code: turns the driver's raw logs into stats.json and attempts.csv.
import csv, json, sys, statistics, collections, math
rundir, outdir = sys.argv[1], sys.argv[2]
meta = json.load(open(rundir + '/run_meta.json')) if len(sys.argv) < 4 else {}
rows = list(csv.DictReader(open(rundir + '/attempts_raw.csv')))
via = list(csv.DictReader(open(rundir + '/via.csv')))
scor = list(csv.DictReader(open(rundir + '/scorings.csv')))

def kofn(k, n): return {"k": k, "n": n, "share": (k / n if n else None),
                        "wilson95": wilson(k, n)}
def wilson(k, n, z=1.96):
    if n == 0: return None
    p = k / n; d = 1 + z*z/n; c = (p + z*z/(2*n)) / d; h = z*math.sqrt(p*(1-p)/n + z*z/(4*n*n)) / d
    return [round(c-h, 5), round(c+h, 5)]
def qs(x):
    x = sorted(x); n = len(x)
    if n == 0: return None
    def q(p):
        i = p*(n-1); lo = int(math.floor(i)); hi = min(lo+1, n-1); f = i-lo
        return x[lo]*(1-f)+x[hi]*f
    return {"n": n, "min": x[0], "q05": q(.05), "q10": q(.10), "q25": q(.25), "median": q(.5), "q75": q(.75),
            "q90": q(.90), "q95": q(.95), "max": x[-1], "mean": statistics.mean(x)}
def hist_int(x): c = collections.Counter(x); return {str(k): c[k] for k in sorted(c)}
def hist_bins(x, edges):
    out = collections.OrderedDict()
    for a, b in zip(edges[:-1], edges[1:]):
        out[f"[{a},{b})"] = sum(1 for v in x if a <= v < b)
    out[f">={edges[-1]}"] = sum(1 for v in x if v >= edges[-1])
    return out

# drop an unfinished last via point if the run was cut (via points with neither reach result)
rot = [r for r in rows if r['kind'] == 'rot_trial']
vm = [r for r in rows if r['kind'] == 'via_missed']
con = [r for r in rot if r['outcome'] == 'contact' and r['first_cost'] != '']
n_via = len(via); n_via_missed = sum(v['outcome'] == 'missed' for v in via)
S = {}
S["source"] = {"simulator": "uscbp/mns (Oztop 2002 HV/LGM Java simulator), snapshot e8e5c16c973d2201cbcfd9bb4560956aaf1a47fb",
               "resource_file": "KolParameters.res (the only .res file in the snapshot; read by HV() via Resource.read(HV.RESfile))",
               "object": "BAR = objects/ibar.seg (hexagonal prism, radius 100, length ~700) -- HV.domoreHV() setObject(\"BAR\")",
               "object_files_from": "jbonaiuto/mns2 objects/*.seg (uscbp/mns index has no objects/ folder)",
               "run": meta}
S["definitions"] = {
    "via_point_attempt": "one hand-offset draw (Object3d.newBabbleAttempt_init) followed by REACH1 of the wrist to objectCenter+offset (Jacobian transpose, success if error<3, else fail after 50 ticks)",
    "rotation_trial": "one random wrist rotation tried from a reached via point (tickBabble REACH2, up to MAXROTATE=25 per via point); the plan = (offset, rotation)",
    "attempt": "attempts.csv has one row per rotation trial plus one row per missed via point (kind=via_missed)",
    "contact": "REACH2 ends with Object3d.segmentCollision(obj)>0 (any arm/hand segment end or midpoint inside the object) -> chmod(babble_REACH2OK) -> enclosure (GRASP1) -> scoring",
    "first_scoring": "the first reinforceGrasp() call after a REACH2OK; the simulator then keeps re-enclosing and re-scoring the SAME grasp until babble_succ%30==1 (so 30 scorings per contact except the very first one)",
    "positive": "reward>0, i.e. contc>=2 and graspCost<costThreshold=0.75 (reward=1.5-cost)",
    "successful_grasp": "first scoring positive"}
S["n_attempts_total_rows"] = len(rows)
S["via_points"] = {"attempted": n_via, "missed": kofn(n_via_missed, n_via),
                   "reach1_ticks_when_reached": qs([int(v['reach1_ticks']) for v in via if v['outcome'] == 'reached'])}
n_rot_done = len(rot)
S["rotation_trials"] = {"n": n_rot_done,
    "contact": kofn(sum(r['outcome'] == 'contact' for r in rot), n_rot_done),
    "center_reached_without_contact": kofn(sum(r['outcome'] == 'center_no_contact' for r in rot), n_rot_done),
    "timeout_no_contact": kofn(sum(r['outcome'] == 'timeout_no_contact' for r in rot), n_rot_done),
    "reach2_ticks_at_contact": hist_int([int(r['reach2_ticks']) for r in rot if r['outcome'] == 'contact']),
    "first_colliding_segment_at_contact": dict(collections.Counter(r['reach2_collision_segment'] for r in rot if r['outcome'] == 'contact').most_common()),
    "rotations_per_reached_via_point": hist_int(list(collections.Counter(r['via_id'] for r in rot).values()))}
nF = len(con)
fc = [float(r['first_cost']) for r in con]
S["first_scorings"] = {"n": nF,
    "positive": kofn(sum(r['first_positive'] == '1' for r in con), nF),
    "contc_lt2_(reward=-0.05,cost reported 1e20)": kofn(sum(int(r['first_contc']) < 2 for r in con), nF),
    "object_behind_palm_(cost=1e30)": kofn(sum(c >= 1e29 for c in fc), nF),
    "finite_cost": kofn(sum(c < 1e19 for c in fc), nF),
    "object_centre_behind_palm_plane_any_contc": kofn(sum(float(r['first_palm_side']) <= 0 for r in con), nF),
    "contc_histogram_all_first_scorings": hist_int([int(r['first_contc']) for r in con]),
    "palm_contact_all_first_scorings": kofn(sum(r['first_palm'] == '1' for r in con), nF)}
fin = [c for c in fc if c < 1e19]
S["first_scoring_finite_costs"] = {"quantiles": qs(fin),
    "histogram": hist_bins(fin, [0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2, 3, 5, 10, 20, 50]),
    "share_below_costThreshold_0.75": kofn(sum(c < 0.75 for c in fin), len(fin)),
    "share_at_or_below_hillclimb_stop_0.5": kofn(sum(c <= 0.5 for c in fin), len(fin)),
    "note": "ContactList.searchNewton stops as soon as cost<=newton_zero=0.5 (or after newton_MAX_IT=1000 perturbations), so 0.5 is a floor-like stop value: costs in (0.4,0.5] are 'solved' grasps"}
succ = [r for r in con if r['first_positive'] == '1']
nS = len(succ)
S["successful_first_scorings"] = {"n": nS,
    "contc": {"quantiles": qs([int(r['first_contc']) for r in succ]), "histogram": hist_int([int(r['first_contc']) for r in succ])},
    "finger_contacts": {"quantiles": qs([int(r['first_finger_contacts']) for r in succ]), "histogram": hist_int([int(r['first_finger_contacts']) for r in succ])},
    "palm_as_virtual_finger": kofn(sum(r['first_palm'] == '1' for r in succ), nS),
    "thumb_segment_in_contact": kofn(sum('THUMB' in r['first_contacts'] for r in succ), nS),
    "cost": qs([float(r['first_cost']) for r in succ]),
    "reward": qs([float(r['first_reward']) for r in succ]),
    "contact_segment_frequency": dict(collections.Counter(s for r in succ for s in r['first_contacts'].split(';') if s).most_common())}
mult = [r for r in con if int(r['first_contc']) >= 2 and float(r['first_cost']) < 1e19]
S["first_scorings_with_contc_ge2_and_finite_cost"] = {"n": len(mult),
    "contc_histogram": hist_int([int(r['first_contc']) for r in mult]),
    "palm": kofn(sum(r['first_palm'] == '1' for r in mult), len(mult))}
# reward values of first scorings
S["first_scoring_rewards"] = {"histogram": dict(collections.Counter(round(float(r['first_reward']), 2) if float(r['first_reward']) < 0 else 'positive' for r in con)),
                              "positive_reward_quantiles": qs([float(r['first_reward']) for r in succ])}
# plan-level estimate (each plan with its own via point)
pm = n_via_missed / n_via if n_via else 0
S["plan_level_estimate"] = {"p_via_missed": pm,
    "p_contact_given_via_reached": S["rotation_trials"]["contact"]["share"],
    "p_positive_first_scoring_given_via_reached": (nS / n_rot_done if n_rot_done else None),
    "p_positive_per_plan": ((1 - pm) * nS / n_rot_done if n_rot_done else None),
    "note": "the simulator re-uses one reached via point for up to 25 rotations; these products give the rate for a design that draws a new via point with every plan"}
# by object tilt
bt = {}
for tilt in sorted(set(r['tilt_deg'] for r in rot)):
    rr = [r for r in rot if r['tilt_deg'] == tilt]; cc = [r for r in con if r['tilt_deg'] == tilt]
    vv = [v for v in via if v['tilt_deg'] == tilt]
    bt[tilt] = {"via_points": len(vv), "via_missed": sum(v['outcome'] == 'missed' for v in vv),
                "rotation_trials": len(rr), "contact": sum(r['outcome'] == 'contact' for r in rr),
                "first_positive": kofn(sum(r['first_positive'] == '1' for r in cc), len(cc)),
                "first_contc_lt2": sum(int(r['first_contc']) < 2 for r in cc)}
S["by_object_tilt_deg"] = bt
# positive first scoring by plan parameter (marginals)
def by(key):
    out = {}
    for v in sorted(set(r[key] for r in con), key=float):
        cc = [r for r in con if r[key] == v]
        out[v] = {"k": sum(r['first_positive'] == '1' for r in cc), "n": len(cc)}
    return out
S["first_positive_by_parameter"] = {"off_par_deg": by('off_par_deg'), "off_mer_deg": by('off_mer_deg'),
                                    "bank_deg": by('bank_deg'), "tilt_cmd_deg": by('tilt_cmd_deg')}
# all scorings incl. repeated re-enclosures (what the learning rule actually receives)
sc_cost = [float(s['cost']) for s in scor]
S["all_scorings_including_repeats"] = {"n": len(scor),
    "positive": kofn(sum(float(s['reward']) > 0 for s in scor), len(scor)),
    "scorings_per_contact": hist_int([int(r['n_scorings']) for r in con]),
    "positive_by_scoring_index_0_5_10_29": {str(i): kofn(sum(float(s['reward']) > 0 for s in scor if s['scoring_idx'] == str(i)),
                                                         sum(1 for s in scor if s['scoring_idx'] == str(i))) for i in (0, 1, 5, 10, 29)},
    "finite_cost_quantiles": qs([c for c in sc_cost if c < 1e19])}
# wrist actually held at scoring vs commanded (weighted restore after collision blends toward via posture)
S["wrist_at_first_scoring_minus_commanded_deg"] = {
    "abs_bank_error": qs([abs(float(r['first_wristz_deg']) - float(r['bank_deg'])) for r in con]),
    "abs_tilt_error": qs([abs(float(r['first_wristx_deg']) - float(r['tilt_cmd_deg'])) for r in con])}
# plan parameter marginals (uniform check)
S["plan_parameter_counts"] = {"off_par_deg": hist_int([round(float(v['off_par_deg'])) for v in via]),
                              "off_mer_deg": hist_int([round(float(v['off_mer_deg'])) for v in via]),
                              "bank_deg": hist_int([round(float(r['bank_deg']), 2) for r in rot]),
                              "tilt_cmd_deg": hist_int([round(float(r['tilt_cmd_deg']), 1) for r in rot])}
json.dump(S, open(outdir + '/stats.json', 'w'), indent=1)
# attempts.csv = raw rows (already one per attempt)
with open(outdir + '/attempts.csv', 'w', newline='') as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys())); w.writeheader(); w.writerows(rows)
print(json.dumps({k: S[k] for k in ("via_points", "rotation_trials", "first_scorings")}, indent=1)[:3000])
