"""The world around the clouds: the air, the clock, the wind, the simulated weather, the painted layer."""
