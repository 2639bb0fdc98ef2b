"""A python: law for tests/python/test_session.py: every vehicle it drives at wave(t), a speed
the robots' settings must shape; the test commands the same speeds from a session."""


def wave(time):
    """m/s: 8 and 1 in turn, 5 s each."""
    return 8.0 if int(time // 5.0) % 2 == 0 else 1.0


class Wave:
    def __init__(self, parameters, run):
        pass

    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):
        return speed * 0.0 + wave(time)
