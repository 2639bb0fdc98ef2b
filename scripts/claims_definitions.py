"""The paper's circuit claims S1-S7 as scripts/score_claims.py scores them: every definition and tolerance is a
named constant, written down with the paper's sentence it scores (CLAIMS) before any result was looked at."""

CONTROLS = ("previous", "acc1", "acc2")

# S1 (IV-D): at every N in EQUAL_COUNTS, (max - min) / max of the three mean velocities <= EQUAL_SPREAD.
EQUAL_COUNTS = range(1, 7)
EQUAL_SPREAD = 0.01
# S2 (IV-D): at >= LOWEST_MAJORITY of the N in LOWEST_COUNTS, v_acc2 < (1 - LOWEST_MARGIN) min(v_prev, v_acc1).
LOWEST_COUNTS = range(7, 13)
LOWEST_MARGIN = 0.01
LOWEST_MAJORITY = 4
# S3 (IV-B, IV-D): the breakdown count N_b is the smallest N from which v_prev < BROKEN_RATIO v_acc1 at every
# N up to DENSE_ROBOTS; met when N_b lies in BREAKDOWN_RANGE and both ACCs are faster than the previous control
# at every N >= N_b. Scored over BREAKDOWN_COUNTS (N_b >= 12 needs 11 to be there and not broken down).
BROKEN_RATIO = 0.8
BREAKDOWN_RANGE = (12, 15)
DENSE_ROBOTS = 20
BREAKDOWN_COUNTS = range(BREAKDOWN_RANGE[0] - 1, DENSE_ROBOTS + 1)
# S4 (IV-B): at DENSE_ROBOTS, v_prev < v_acc2 < v_acc1, each within DENSE_TOLERANCE (relative) of the paper's.
PAPER_DENSE_VELOCITY = {"previous": 0.21, "acc1": 0.89, "acc2": 0.75}  # m/s
DENSE_TOLERANCE = 0.10
# The jam claims read the 20-robot runs' first WINDOW_END s (Fig. 6). A congestion is at least
# CONGESTION_SIZE robots stopped together: `jamlab analyze` clusters of robots slower than the run's
# damper.stopped_speed, neighbours within the run's jam.cluster_gap, counted from their first step
# (minimum duration 0).
WINDOW_END = 1000.0  # s
CONGESTION_SIZE = 3  # robots
# S5 (IV-B): the previous control's first congestion appears within JAM_START_RANGE, after a flow in which no
# robot that had moved stopped and moved again (the robots forming it stop before t_jam and stand to t_jam); a
# congestion is
# there in every window of PERSIST_WINDOW s from then to WINDOW_END; its front moves at JAM_FRONT_SPEED
# +- JAM_FRONT_TOLERANCE m/s (analyze's duration-weighted front speed; negative = upstream).
JAM_START_RANGE = (100.0, 300.0)  # s
PERSIST_WINDOW = 20.0  # s
JAM_FRONT_SPEED = -0.2  # m/s
JAM_FRONT_TOLERANCE = 0.1  # m/s
# S6 (IV-B): ACC (I) has a congestion after the start-up; the last one ends within SOLVED_RANGE; no robot is
# stopped after NO_STOP_AFTER (to WINDOW_END); the coefficient of variation of the distances between
# neighbours (front to front around the loop), averaged over the times in SPACING_WINDOW, is at most SPACING_CV.
SOLVED_RANGE = (300.0, 500.0)  # s
NO_STOP_AFTER = 500.0  # s
SPACING_WINDOW = (900.0, 1000.0)  # s
SPACING_CV = 0.05
# S7 (IV-B): ACC (II) has no congestion after the start-up, and its moving-leader damper acts (trajectory
# column damper = MOVING_DAMPER) in at least one robot-step after it.
MOVING_DAMPER = "moving"
# The start-up ends when every robot of the run (circuit.robots) has entered and moved (driven at least
# damper.stopped_speed).
THRESHOLDS = {  # as written into --json
    "equal_counts": list(EQUAL_COUNTS), "equal_spread": EQUAL_SPREAD, "lowest_counts": list(LOWEST_COUNTS),
    "lowest_margin": LOWEST_MARGIN, "lowest_majority": LOWEST_MAJORITY, "broken_ratio": BROKEN_RATIO,
    "breakdown_range": BREAKDOWN_RANGE, "dense_robots": DENSE_ROBOTS, "paper_dense_velocity": PAPER_DENSE_VELOCITY,
    "dense_tolerance": DENSE_TOLERANCE, "window_end": WINDOW_END, "congestion_size": CONGESTION_SIZE,
    "jam_start_range": JAM_START_RANGE, "persist_window": PERSIST_WINDOW, "jam_front_speed": JAM_FRONT_SPEED,
    "jam_front_tolerance": JAM_FRONT_TOLERANCE, "solved_range": SOLVED_RANGE, "no_stop_after": NO_STOP_AFTER,
    "spacing_window": SPACING_WINDOW, "spacing_cv": SPACING_CV, "moving_damper": MOVING_DAMPER,
}
# Each claim: the paper's sentence(s) it scores, and the definition scored (docs/reproduction.md shows both).
CLAIMS = {
    "S1": ("IV-D: \"Up to 6 robots, ... three control techniques resulted in the same average velocities.\"",
           f"at every N = 1-6, (max - min) / max of the three mean velocities <= {EQUAL_SPREAD:.0%}"),
    "S2": ("IV-D: \"After that up to 12 robots, ACC (II) resulted in the lowest average velocity due to the damping "
           "force by the preceding moving robot.\"",
           f"at >= {LOWEST_MAJORITY} of N = 7-12, v_acc2 < (1 - {LOWEST_MARGIN:.0%}) x min(v_prev, v_acc1)"),
    "S3": ("IV-B: \"when the number of robots was more than 12, the robots finished circulating earlier than they "
           "did in the result of the previous control ... the congestion ... emerged spontaneously at the so-called "
           "phase transition point\"; IV-D: \"For more than 12 robots ... the average velocity was drastically "
           "decreased.\"",
           f"N_b = the smallest N from which v_prev < {BROKEN_RATIO:g} x v_acc1 at every N up to {DENSE_ROBOTS}: "
           f"{BREAKDOWN_RANGE[0]} <= N_b <= {BREAKDOWN_RANGE[1]}, and v_acc1 > v_prev and v_acc2 > v_prev at every "
           f"N >= N_b"),
    "S4": ("IV-B: \"The average velocities of the 20 robots were 0.21 (previous control), 0.89 (ACC (I)), and 0.75 "
           "(ACC (II)) [m/s].\"",
           f"at {DENSE_ROBOTS} robots v_prev < v_acc2 < v_acc1, each within +-{DENSE_TOLERANCE:.0%} of 0.21 / 0.89 / "
           f"0.75 m/s"),
    "S5": ("IV-B: \"The previous control resulted in the congestion of the robots around 200 seconds later as shown "
           "in Fig. 6(a); then, the congestion was not solved until the end of the simulation. ... The congestion, "
           "then, moved in the opposite direction at a velocity of 0.2 [m/s] while maintaining its size.\"",
           f"previous, {DENSE_ROBOTS} robots, first {WINDOW_END:g} s: the first congestion (>= {CONGESTION_SIZE} "
           f"robots stopped together) appears at t_jam in [{JAM_START_RANGE[0]:g}, {JAM_START_RANGE[1]:g}] s; before "
           f"t_jam no robot that had moved stopped and moved again (the robots forming it stand from their stop to "
           f"t_jam); a congestion in every {PERSIST_WINDOW:g} s window from t_jam to {WINDOW_END:g} s; its front at "
           f"{JAM_FRONT_SPEED:g} +- {JAM_FRONT_TOLERANCE:g} m/s"),
    "S6": ("IV-B: \"In Fig. 6(b), on the other hand, the proposed ACC (I) solved the congestion around 400 seconds "
           "later; after that, each robot circulated while maintaining equal intervals.\"",
           f"ACC (I), {DENSE_ROBOTS} robots: a congestion after the start-up; the last congestion ends in "
           f"[{SOLVED_RANGE[0]:g}, {SOLVED_RANGE[1]:g}] s; no robot stopped after {NO_STOP_AFTER:g} s (to "
           f"{WINDOW_END:g} s); spacing CV over {SPACING_WINDOW[0]:g}-{SPACING_WINDOW[1]:g} s <= {SPACING_CV:g}"),
    "S7": ("IV-B: \"Fig. 6(c) shows the result with the use of the ACC (II). As can be seen in this figure, the "
           "congestion was not formed. ... In fact, deceleration behavior was sometimes observed\"",
           f"ACC (II), {DENSE_ROBOTS} robots: no congestion after the start-up (every robot entered and moved), to "
           f"{WINDOW_END:g} s; the moving-leader damper acts (damper = {MOVING_DAMPER}) in at least one robot-step "
           f"after it"),
}
CLAIM_NAMES = tuple(CLAIMS)
