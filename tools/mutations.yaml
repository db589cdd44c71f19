# Named mutations of the simulation, the learner, the trial loop, the metrics and the verdicts:
# each one small wrong change (`old`, which must occur exactly once in `path`, becomes
# `new`), against the tests that should notice it. `make mutate` (tools/mutations.py) runs
# them all and writes reports/dev/mutations.json. `equivalent: WHY` marks a mutation judged
# unable to change behaviour.
- name: no profit sharing at a collision
  path: mrbench/learn/dqn.py
  old: '            self.replay.share_profit(reward, self.ps_k, self.ps_beta)'
  new: '            pass'
  tests:
  - tests/test_trial.py
  - tests/test_dqn.py
- name: a collision in training is never restarted
  path: mrbench/env/multi_robot.py
  old: '                    self.scene.restart(i)'
  new: '                    pass'
  tests:
  - tests/test_env.py
  - tests/test_rules.py
- name: the frozen robot acts in learning mode
  path: mrbench/trial/loop.py
  old: '    modes = {a: Mode.LEARNING if a in stage.learning else Mode.FROZEN for a in stage.present}'
  new: '    modes = {a: Mode.LEARNING for a in stage.present}'
  tests:
  - tests/test_trial.py
- name: a collision bootstraps (not terminal)
  path: mrbench/learn/dqn.py
  old: '            y = rewards + self.gamma * (1.0 - dones) * best'
  new: '            y = rewards + self.gamma * best'
  tests:
  - tests/test_dqn.py
- name: updates start one step late
  path: mrbench/learn/dqn.py
  old: '        return self.learn_steps > self.warmup'
  new: '        return self.learn_steps > self.warmup + 1'
  tests:
  - tests/test_dqn.py
- name: a head-on crossing counts as an overtake
  path: mrbench/trial/metrics.py
  old: '                if forward[pair[0]] and forward[pair[1]]:'
  new: '                if True:'
  tests:
  - tests/test_rules.py
- name: the restart turns away from the road
  path: mrbench/sim/scene.py
  old: '            turn = self.rotate if left > right else -self.rotate  # ties turn clockwise'
  new: '            turn = -self.rotate if left > right else self.rotate'
  tests:
  - tests/test_scene.py
- name: the clockwise restart reads the island on the left
  path: mrbench/sim/scene.py
  old: '        score = np.where((left == 0) & (right > 0), road, -1e9 + right - left)'
  new: '        score = np.where((right == 0) & (left > 0), road, -1e9 + left - right)'
  tests:
  - tests/test_rules.py
- name: a contact is charged to both under maker
  path: mrbench/sim/scene.py
  old: '                charged = makers if self.contact == "maker" else (int(i), int(j))'
  new: '                charged = (int(i), int(j))'
  tests:
  - tests/test_rules.py
- name: verdict (c) reversed
  path: mrbench/report/verdicts.py
  old: '    word = "reproduced" if comp.probability > 0.5 else "not reproduced"'
  new: '    word = "reproduced" if comp.probability < 0.5 else "not reproduced"'
  tests:
  - tests/test_report.py
- name: verdict (a) always reproduced
  path: mrbench/report/verdicts.py
  old: '    if walls.low > 0 and robots.low > 0:'
  new: '    if True:'
  tests:
  - tests/test_report.py
- name: verdict (b) reproduced on any mean
  path: mrbench/report/verdicts.py
  old: '    if (lows > 0).any():'
  new: '    if (means >= 0).any():'
  tests:
  - tests/test_report.py
- name: Fig. 6 counts a contact twice
  path: mrbench/report/collisions.py
  old: '    return train["robot"].astype(float) / 2, False'
  new: '    return train["robot"].astype(float), False'
  tests:
  - tests/test_report.py
- name: γ changed in conf/
  path: mrbench/conf/agent/dqn.yaml
  old: 'gamma: 0.95 '
  new: 'gamma: 0.99 '
  tests:
  - tests/test_config.py
- name: the target refreshes every 500 updates
  path: mrbench/conf/agent/dqn.yaml
  old: 'target_update: 100 '
  new: 'target_update: 500 '
  tests:
  - tests/test_config.py
- name: ε never decays
  path: mrbench/learn/dqn.py
  old: '        frac = min(1.0, (self.learn_steps - self.epsilon_from) / self.eps_steps)'
  new: '        frac = 0.0'
  tests:
  - tests/test_dqn.py
- name: the warm-up acts greedily
  path: mrbench/learn/dqn.py
  old: (self.warming_up or self.rng.random() < self.epsilon)
  new: (self.rng.random() < self.epsilon)
  tests:
  - tests/test_dqn.py
- name: greedy takes the worst action
  path: mrbench/learn/dqn.py
  old: '        return q.argmax(dim=1).cpu().numpy()'
  new: '        return q.argmin(dim=1).cpu().numpy()'
  tests:
  - tests/test_dqn.py
- name: the TD target reads the online network
  path: mrbench/learn/dqn.py
  old: '            best = self.target(next_obs).max(dim=1).values'
  new: '            best = self.q(next_obs).max(dim=1).values'
  tests:
  - tests/test_dqn.py
- name: squared loss instead of eq. 3's Huber
  path: mrbench/learn/dqn.py
  old: '        loss = F.smooth_l1_loss(q, y)'
  new: '        loss = F.mse_loss(q, y)'
  tests:
  - tests/test_dqn.py
- name: the target network is never refreshed
  path: mrbench/learn/dqn.py
  old: '            self.target.load_state_dict(self.q.state_dict())'
  new: '            pass'
  tests:
  - tests/test_dqn.py
- name: profit sharing weighs by β^(i−1)
  path: mrbench/learn/replay.py
  old: '            self.rewards[(t - i) % self.capacity] += beta**i * reward'
  new: '            self.rewards[(t - i) % self.capacity] += beta ** (i - 1) * reward'
  tests:
  - tests/test_replay.py
- name: profit sharing crosses into the previous episode
  path: mrbench/learn/replay.py
  old: '            if self.starts[(t - i + 1) % self.capacity] or t - i < oldest:'
  new: '            if t - i < oldest:'
  tests:
  - tests/test_replay.py
- name: an episode's first state pairs with the last episode's frame
  path: mrbench/learn/replay.py
  old: '        slots[:, 1] = np.where(self.starts[i], j, j - 1)'
  new: '        slots[:, 1] = j - 1'
  tests:
  - tests/test_replay.py
- name: the newest transition is sampled before its next frame exists
  path: mrbench/learn/replay.py
  old: '        newest = self.count - 2'
  new: '        newest = self.count - 1'
  tests:
  - tests/test_replay.py
- name: the frozen robot keeps storing experience
  path: mrbench/trial/loop.py
  old: "            for a in stage.learning:\n                done = "
  new: "            for a in stage.present:\n                done = "
  tests:
  - tests/test_trial.py
- name: the transition after a collision is not an episode start
  path: mrbench/trial/loop.py
  old: '                trial.starts[a] = done'
  new: '                trial.starts[a] = False'
  tests:
  - tests/test_trial.py
- name: a stage's ε restart is skipped
  path: mrbench/trial/loop.py
  old: '        if stage.restart_epsilon:'
  new: '        if False:'
  tests:
  - tests/test_trial.py
  - tests/test_curriculum.py
- name: the replay stores the previous image as the state's
  path: mrbench/trial/loop.py
  old: '                frame = obs[a][0]'
  new: '                frame = obs[a][1]'
  tests:
  - tests/test_trial.py
- name: evaluations start inside the warm-up
  path: mrbench/trial/loop.py
  old: '            if trial.env_step >= warmup and trial.env_step % eval_every == 0:'
  new: '            if trial.env_step % eval_every == 0:'
  tests:
  - tests/test_trial.py
- name: multi_step counts the slow robot's stage too
  path: mrbench/trial/loop.py
  old: '            trial.multi_step += int(full)'
  new: '            trial.multi_step += 1'
  tests:
  - tests/test_trial.py
- name: the curriculum's last stage counts stage 1 as three-robot steps
  path: mrbench/config/curriculum.py
  old: |2-
            if set(present) == set(agents):
                full_steps += steps
  new: |2-
            if True:
                full_steps += steps
  tests:
  - tests/test_curriculum.py
- name: the slow robot moves at full speed
  path: mrbench/sim/kinematics.py
  old: '    moves = table[np.asarray(actions, dtype=np.int64)] * np.asarray(speeds)[:, None]'
  new: '    moves = table[np.asarray(actions, dtype=np.int64)].copy()'
  tests:
  - tests/test_kinematics.py
- name: moves in the world frame, not the robot's
  path: mrbench/sim/kinematics.py
  old: '    out[:, 0] += cos * moves[:, 0] - sin * moves[:, 1]'
  new: '    out[:, 0] += moves[:, 0]'
  tests:
  - tests/test_kinematics.py
- name: rotations turn the other way
  path: mrbench/sim/kinematics.py
  old: '    out[:, 2] = wrap_angle(poses[:, 2] + moves[:, 2])'
  new: '    out[:, 2] = wrap_angle(poses[:, 2] - moves[:, 2])'
  tests:
  - tests/test_kinematics.py
- name: a wall is hit only at the robot's centre
  path: mrbench/sim/scene.py
  old: '        wall = self.arena.clearance(proposed[:, :2]) < self.radius  # (N,)'
  new: '        wall = self.arena.clearance(proposed[:, :2]) < 0  # (N,)'
  tests:
  - tests/test_scene.py
- name: robots touch at one radius apart
  path: mrbench/sim/scene.py
  old: np.triu(gaps < 2 * self.radius)
  new: np.triu(gaps < self.radius)
  tests:
  - tests/test_scene.py
  - tests/test_rules.py
- name: a colliding move is kept
  path: mrbench/sim/scene.py
  old: '            final = np.where(undone[:, None], self.poses, proposed)'
  new: '            final = proposed'
  tests:
  - tests/test_scene.py
- name: the clockwise restart may keep the heading
  path: mrbench/sim/scene.py
  old: '        turns = np.array([k * self.rotate for k in range(1, steps)])'
  new: '        turns = np.array([k * self.rotate for k in range(steps)])'
  tests:
  - tests/test_rules.py
- name: the clockwise restart ignores what lies ahead of the body
  path: mrbench/sim/scene.py
  old: '        score = np.where(blocked, score - 1e12, score)'
  new: '        score = np.where(blocked, score, score)'
  tests:
  - tests/test_rules.py
- name: the clockwise restart counts a robot ahead as a wall
  path: mrbench/sim/scene.py
  old: '        wall = (row != self.road_value) & (row != self.robot_value)  # (T, columns) bool'
  new: '        wall = row != self.road_value  # (T, columns) bool'
  tests:
  - tests/test_rules.py
- name: the clockwise restart's look ahead spans the whole row
  path: mrbench/sim/optics.py
  old: '    return slice(max(0, math.ceil(width / 2 - half)), min(width, math.floor(width / 2 + half)))'
  new: '    return slice(0, width)'
  tests:
  - tests/test_rules.py
- name: the clockwise restart's look ahead is blocked by one pixel
  path: mrbench/sim/scene.py
  old: 'AHEAD_BLOCKED: Final[float] = 0.25'
  new: 'AHEAD_BLOCKED: Final[float] = 0.0'
  tests:
  - tests/test_rules.py
- name: the restart backs up forwards
  path: mrbench/sim/scene.py
  old: '        xy = np.stack([x - distances * math.cos(yaw), y - distances * math.sin(yaw)], axis=1)'
  new: '        xy = np.stack([x + distances * math.cos(yaw), y + distances * math.sin(yaw)], axis=1)'
  tests:
  - tests/test_scene.py
- name: the restart backs up through a wall
  path: mrbench/sim/scene.py
  old: '        last = blocked[0] - 1 if len(blocked) else len(distances) - 1'
  new: '        last = len(distances) - 1'
  tests:
  - tests/test_scene.py
- name: distance sensors read from the robot's centre
  path: mrbench/sim/scene.py
  old: '        start = centre[:, None] + unit * (self.radius + RAY_EPS)'
  new: '        start = centre[:, None] + unit * RAY_EPS'
  tests:
  - tests/test_scene.py
  - tests/test_env.py
- name: far when any sensor is far
  path: mrbench/env/reward.py
  old: '    return bool(min(sensors) >= far_distance)'
  new: '    return bool(max(sensors) >= far_distance)'
  tests:
  - tests/test_reward.py
- name: the far rewards shift by one action
  path: mrbench/env/reward.py
  old: '        return float(cfg.far_by_action[action])'
  new: '        return float(cfg.far_by_action[(action + 1) % len(cfg.far_by_action)])'
  tests:
  - tests/test_reward.py
- name: the slow robot passing a fast one counts
  path: mrbench/trial/metrics.py
  old: '        self.pairs = [(f, s) for f in fast for s in slow]'
  new: '        self.pairs = [(f, s) for f in fast for s in slow] + [(s, f) for f in fast for s in slow]'
  tests:
  - tests/test_rules.py
- name: jitter across the line counts again
  path: mrbench/trial/metrics.py
  old: |2
                    self.best[pair] = level
  new: |2
                    pass
  tests:
  - tests/test_rules.py
- name: a contact counts once per robot in the window
  path: mrbench/trial/metrics.py
  old: '            self.contacts += sum(a < other for other in infos[a]["touched"])'
  new: '            self.contacts += len(infos[a]["touched"])'
  tests:
  - tests/test_rules.py
  - tests/test_trial.py
- name: verdict (a) tests walls from the middle third to the last
  path: mrbench/report/measures.py
  old: '        paired(walls[:, 0], walls[:, 1]),'
  new: '        paired(walls[:, 1], walls[:, 2]),'
  tests:
  - tests/test_report.py
- name: verdict (a) tests robots from the first third to the middle
  path: mrbench/report/measures.py
  old: '        paired(robots[:, 1], robots[:, 2]),'
  new: '        paired(robots[:, 0], robots[:, 1]),'
  tests:
  - tests/test_report.py
- name: verdict (c) ignores its p-value
  path: mrbench/report/verdicts.py
  old: '    if np.isnan(comp.p_value) or comp.p_value >= settings().alpha:'
  new: '    if np.isnan(comp.p_value):'
  tests:
  - tests/test_report.py
- name: verdict (b) not reproduced while robots still overtake
  path: mrbench/report/verdicts.py
  old: '    if (means == 0).all():'
  new: '    if (lows <= 0).all():'
  tests:
  - tests/test_report.py
- name: batch size changed in conf/
  path: mrbench/conf/agent/dqn.yaml
  old: 'batch_size: 32 '
  new: 'batch_size: 64 '
  tests:
  - tests/test_config.py
- name: warm-up changed in conf/
  path: mrbench/conf/agent/dqn.yaml
  old: 'warmup: 500 '
  new: 'warmup: 1000 '
  tests:
  - tests/test_config.py
- name: ε's schedule changed in conf/
  path: mrbench/conf/agent/dqn.yaml
  old: '  steps: 12500'
  new: '  steps: 10000'
  tests:
  - tests/test_config.py
- name: a test run's limit changed in conf/
  path: mrbench/conf/config.yaml
  old: '  max_steps: 500 '
  new: '  max_steps: 1000 '
  tests:
  - tests/test_config.py
- name: test runs per evaluation changed in conf/
  path: mrbench/conf/config.yaml
  old: '  eval_runs: 10 '
  new: '  eval_runs: 5 '
  tests:
  - tests/test_config.py
- name: a restarted robot's state keeps its image from before the collision
  path: mrbench/env/multi_robot.py
  old: '            prev = self._images[i] if restarted and collisions[i] else previous[i]'
  new: '            prev = previous[i]'
  tests:
  - tests/test_env.py
  - tests/test_trial.py
- name: the observation's two frames swapped
  path: mrbench/env/multi_robot.py
  old: '            obs[agent] = np.stack([self._images[i], prev])'
  new: '            obs[agent] = np.stack([prev, self._images[i]])'
  tests:
  - tests/test_env.py
  - tests/test_trial.py
- name: a test run goes on after a collision
  path: mrbench/env/multi_robot.py
  old: '        ended = self.mode == "test" and any(c is not None for c in collisions)'
  new: '        ended = False'
  tests:
  - tests/test_env.py
  - tests/test_trial.py
- name: test runs restart a robot that collides
  path: mrbench/env/multi_robot.py
  old: |2-
            if self.mode == "train":
                for i, c in enumerate(collisions):
  new: |2-
            if True:
                for i, c in enumerate(collisions):
  tests:
  - tests/test_env.py
  - tests/test_trial.py
- name: a test run lasts one step past its limit
  path: mrbench/env/multi_robot.py
  old: '        cut = self.mode == "test" and not ended and self.t >= self.max_steps'
  new: '        cut = self.mode == "test" and not ended and self.t > self.max_steps'
  tests:
  - tests/test_env.py
  - tests/test_trial.py
- name: every evaluation starts from the first one's starts
  path: mrbench/trial/evaluate.py
  old: '            o, infos = env.reset(seed=eval_seed(k, j))'
  new: '            o, infos = env.reset(seed=eval_seed(0, j))'
  tests:
  - tests/test_trial.py
- name: a test run ended by a contact is credited to the robot met
  path: mrbench/trial/evaluate.py
  old: '        return {"ended_by": "+".join(makers), "partner": partner, "end": "robot"}'
  new: '        return {"ended_by": partner, "partner": "+".join(makers), "end": "robot"}'
  tests:
  - tests/test_rules.py
  - tests/test_trial.py
- name: the maker rule skips the move-alone test
  path: mrbench/sim/scene.py
  old: |2-
            if alone:
                return alone
  new: |2-
            if False:
                return alone
  tests:
  - tests/test_rules.py
- name: the clockwise restart ignores the road ahead
  path: mrbench/sim/scene.py
  old: '        score = np.where((left == 0) & (right > 0), road, -1e9 + right - left)'
  new: '        score = np.where((left == 0) & (right > 0), 0, -1e9 + right - left)'
  tests:
  - tests/test_rules.py
- name: a window's progress is the distance from the reset
  path: mrbench/trial/metrics.py
  old: '            self.progress[a] += infos[a]["s"] - before[a]'
  new: '            self.progress[a] += infos[a]["s"]'
  tests:
  - tests/test_rules.py
  - tests/test_trial.py
- name: the worlds' final scores all from the experiment reported
  path: mrbench/report/worlds.py
  old: '    return [world(name, exp, finals[name]) for name, exp in exps.items()]'
  new: '    return [world(name, list(exps.values())[-1], finals[name]) for name in exps]'
  tests:
  - tests/test_report.py::test_the_paper_world_is_reported_beside_the_first_world
- name: a world's contact rule read from its restart's key
  path: mrbench/report/worlds.py
  old: ("a contact is charged to", ("robots", "contact")),
  new: ("a contact is charged to", ("robots", "restart", "turn")),
  tests:
  - tests/test_report.py::test_the_paper_world_is_reported_beside_the_first_world
- name: the worlds side by side in the first world's report too
  path: mrbench/report/worlds.py
  old: exp.name == settings().paper_experiments[0] or len(found) < 2
  new: len(found) < 2
  tests:
  - tests/test_report.py::test_the_paper_world_is_reported_beside_the_first_world
- name: 'reasons for (c): a robot''s span from every stage, not those it learns in'
  path: mrbench/report/reasons.py
  old: '    spans = {a: sum(n for s, n in plan if n and stages.learns(s, a)) for a in order}'
  new: '    spans = {a: sum(n for s, n in plan if n) for a in order}'
  tests:
  - tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed
- name: 'reasons for (c): a robot''s frozen windows counted as learning'
  path: mrbench/report/stages.py
  old: '    tr = tr[_present(tr, robot) & learning]'
  new: '    tr = tr[_present(tr, robot)]'
  tests:
  - tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed
- name: 'reasons for (c): the difference taken without − with'
  path: mrbench/report/reasons.py
  old: paired(np.array([with_c[s] for s in seeds]), np.array([without[s] for s in seeds]))
  new: paired(np.array([without[s] for s in seeds]), np.array([with_c[s] for s in seeds]))
  tests:
  - tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed
- name: 'reasons for (c): fixed-order ends read as who made the contact'
  path: mrbench/report/reasons.py
  old: '    if "partner" not in trial.evals:'
  new: '    if False:'
  tests:
  - tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed
- name: '(c) at equal environment steps: the window taken from every evaluation, solo ones too'
  path: mrbench/report/reasons.py
  old: '        measures.curve(c, t, measures.TEST_STEPS)["env_step"]'
  new: '        measures.of(c).query("seed == @t.seed and axis == ''env_step''")["step"]'
  tests:
  - tests/test_report.py::test_c_at_equal_environment_steps_leaves_the_curriculums_solo_stage_out
- name: 'the paper''s no-curriculum condition: the first with that curriculum, a variant too'
  path: mrbench/report/aggregate.py
  old: '        exact = self.conditions.get(f"curriculum={curriculum}")'
  new: '        exact = next((c for c in self.conditions.values() if c.curriculum == curriculum), None)'
  tests:
  - tests/test_report.py::test_the_verdicts_read_the_papers_conditions_beside_a_variant_of_them
- name: a report again leaves an earlier report's figure it no longer draws
  path: mrbench/report/build.py
  old: '            if path.is_file() and path.stem in OWN_STEMS and path.name not in made:'
  new: '            if False:'
  tests:
  - tests/test_report.py::test_a_report_again_drops_the_figures_it_no_longer_draws_and_keeps_other_files
- name: a jammed window needs more than 90 % of its steps
  path: mrbench/report/collisions.py
  old: '    return float((worst >= JAMMED * train["steps"]).sum())'
  new: '    return float((worst > JAMMED * train["steps"]).sum())'
  tests:
  - tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed
- name: no progress recorded counts as 0 % counterclockwise
  path: mrbench/report/collisions.py
  old: '    if not len(rows) or progress.empty:'
  new: '    if not len(rows):'
  tests:
  - tests/test_report.py::test_the_paper_world_is_reported_beside_the_first_world
- name: profit sharing with K − 1 where the learner calls it
  path: mrbench/learn/dqn.py
  old: '            self.replay.share_profit(reward, self.ps_k, self.ps_beta)'
  new: '            self.replay.share_profit(reward, self.ps_k - 1, self.ps_beta)'
  tests:
  - tests/test_dqn.py
- name: the CPU's flags matched as substrings
  path: mrbench/machine/__init__.py
  old: '    return {"model": model, **{flag: flag in flags for flag in FLAGS}}'
  new: '    return {"model": model, **{flag: any(flag in f for f in flags) for flag in FLAGS}}'
  tests:
  - tests/test_machine.py
- name: the mmap threshold below the update's blocks
  path: mrbench/learn/heap.py
  old: 'MMAP_THRESHOLD = 32 * 2**20 '
  new: 'MMAP_THRESHOLD = 16 * 2**20 '
  tests:
  - tests/test_heap.py
- name: the evaluation noise's share of the seeds' variance left unbounded
  path: mrbench/report/measures.py
  old: '    return min(within / between, 1.0)'
  new: '    return within / between'
  tests:
  - tests/test_report.py::test_the_evaluation_noise_share_is_a_share
- name: the curriculum set against none with each condition's noise share given the other
  path: mrbench/report/measures.py
  old: "        evaluation_noise_share(with_c),\n        evaluation_noise_share(without),"
  new: "        evaluation_noise_share(without),\n        evaluation_noise_share(with_c),"
  tests:
  - tests/test_report.py::test_the_curriculum_is_set_against_none_on_final_scores
- name: a paired comparison's smallest possible p taken for its wins, not its seeds
  path: mrbench/report/stats.py
  old: '        return smallest_p(self.difference.n)'
  new: '        return smallest_p(self.wins)'
  tests:
  - tests/test_stats.py::test_the_signed_rank_test_is_exact_for_few_seeds
- name: a config copied for another seed keeps the seed it was composed with
  path: mrbench/config/__init__.py
  old: '            found.seed = int(given.group(1))'
  new: '            pass'
  tests:
  - tests/test_config.py::test_a_sweeps_next_seed_is_the_config_hydra_composes_for_it
- name: a config is copied for another seed whatever its other overrides
  path: mrbench/config/__init__.py
  old: '        if rest and SEED.fullmatch(other[i]):'
  new: '        if SEED.fullmatch(other[i]):'
  tests:
  - tests/test_config.py::test_a_sweeps_next_seed_is_the_config_hydra_composes_for_it
- name: a config copied for another seed skips the seed's range
  path: mrbench/config/__init__.py
  old: '            check_seed(found.seed)  # the rest was checked with the config it came from'
  new: '            pass'
  tests:
  - tests/test_config.py::test_a_sweeps_next_seed_is_the_config_hydra_composes_for_it
- name: the exact check skips a table whose cells differ
  path: mrbench/report/compare.py
  old: '        if a.equals(b):  # NaN equal to NaN; on another dtype, cell by cell below'
  new: '        if True:'
  tests:
  - tests/test_compare.py::test_the_row_by_row_check_says_why_or_where
- name: the stage table drops the robot-ended test runs
  path: mrbench/report/stages.py
  old: '            kinds = ("wall", "robot") if len(present) > 1 else ("wall",)'
  new: '            kinds = ("wall",)'
  tests:
  - tests/test_report.py::test_the_stage_table_credits_each_end_to_the_robots_that_made_it
- name: the viewer's port probe counts a port in TIME_WAIT as taken
  path: mrbench/view/viewer.py
  old: '        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)'
  new: '        pass'
  tests:
  - tests/test_view_cli.py::test_a_port_a_viewer_left_a_moment_ago_is_free_and_a_listened_one_is_not
- name: the bench's table prints the projected experiment under another name
  path: mrbench/bench/table.py
  old: '        f"projected_full_experiment_s: {results[''projected_full_experiment_s'']:.0f} "'
  new: '        f"projected: {results[''projected_full_experiment_s'']:.0f} "'
  tests:
  - tests/test_bench.py::test_the_terminal_view_shows_a_whole_bench_result
