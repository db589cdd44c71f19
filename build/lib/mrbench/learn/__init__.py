"""Learning: the DQN of each robot, its replay memory, optimizer and the curriculum."""
