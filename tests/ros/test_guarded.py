"""Callback boundaries: an unexpected error becomes a refusal with a reason and a log line."""
from __future__ import annotations

from types import SimpleNamespace

from std_srvs.srv import Trigger

from taig_ros.transport.endpoints import guarded, refuse_parameters, refuse_trigger


class _Logger:
    def __init__(self) -> None:
        self.errors: list[str] = []

    def error(self, text: str) -> None:
        self.errors.append(text)


def _node() -> SimpleNamespace:
    logger = _Logger()
    return SimpleNamespace(get_logger=lambda: logger, logger=logger)


def _raises(*_args):
    raise RecursionError("maximum recursion depth exceeded")


def test_a_raising_parameter_callback_refuses_the_change_with_the_reason():
    node = _node()
    result = guarded(node, "parameter change", _raises, refuse_parameters)([object()])
    assert result.successful is False
    assert "parameter change failed: RecursionError" in result.reason
    assert node.logger.errors == [result.reason]


def test_a_raising_service_callback_answers_unsuccessfully():
    node = _node()
    response = guarded(node, "halt", _raises, refuse_trigger)(Trigger.Request(),
                                                              Trigger.Response())
    assert response.success is False and "halt failed: RecursionError" in response.message
    assert node.logger.errors


def test_a_callback_that_works_is_untouched():
    node = _node()
    assert guarded(node, "x", lambda a, b: a + b, refuse_parameters)(2, 3) == 5
    assert node.logger.errors == []
