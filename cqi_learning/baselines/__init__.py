"""Baselines that users of interpretable RL would pick instead of CQI: VIPER over a DQN oracle."""
