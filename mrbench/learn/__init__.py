"""Learning: the DQN of each robot, its network, replay memory and optimizer."""
