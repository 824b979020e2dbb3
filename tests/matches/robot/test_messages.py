import pytest

from matches.robot.messages import MessageBus, MessageConfig


def test_messages_arrive_after_latency_and_rate_is_limited():
    bus = MessageBus(("a", "b", "c"), MessageConfig(rate_hz=4, latency_s=0.2, loss=0.0))
    assert bus.due("a", 0.0)
    bus.send("a", 0.0, {"ball": (1, 2)})
    assert not bus.due("a", 0.1) and bus.due("a", 0.25)
    bus.deliver(0.1)
    assert bus.latest("b") == {}
    bus.deliver(0.2)
    assert bus.latest("b")["a"].payload == {"ball": (1, 2)}
    assert bus.latest("c")["a"].sent_at == 0.0
    assert "a" not in bus.latest("a")


def test_loss_is_seeded_and_close_to_the_configured_rate():
    def lost(seed):
        bus = MessageBus(("a", "b"), MessageConfig(loss=0.3, latency_s=0), seed=seed)
        for i in range(2000):
            bus.send("a", i * 0.25, i)
        return bus.lost

    assert lost(1) == lost(1)
    assert 500 < lost(1) < 700


def test_bad_config():
    with pytest.raises(ValueError, match="loss"):
        MessageConfig(loss=1.5)
    with pytest.raises(ValueError, match="rate_hz"):
        MessageConfig(rate_hz=0)
