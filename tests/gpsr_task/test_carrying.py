"""People carry for the robot: whoever agrees takes up the object the robot named, goes where
the robot leads and puts it on the placement, hands it to the person there or to the operator;
the scripted operator answers the robot's questions at the start."""
from __future__ import annotations

from sim_robots.tasks.gpsr.episode import operator_answers
from sim_robots.tasks.gpsr.fake_world import OPERATOR, OPERATOR_OBJECT, named_object
from sim_robots.tasks.gpsr.library import gpsr_memory
from sim_robots.tasks.gpsr.referee import PersonTruth, Truth
from taig_core import Executor, Outcome
from taig_interfaces_py import Frame


def _serve(world, arena, library, store, parser, text):
    """Run the subtask graph of command ``text`` (as the parent would, from the start)."""
    memory = gpsr_memory(world, arena, store)
    memory.last_question_frame = frame = parser.parse(text)
    result = Executor(library, memory, store, poll_period=0.005).run(store.load(frame.frame))
    assert result.outcome is Outcome.COMPLETED, result.error


def _coke(world):
    return next(o for o in world.objects if o.name == "coke")


def test_a_helper_takes_the_object_to_the_placement(arena, make_house, library, store, parser):
    world = make_house(location="counter")
    _serve(world, arena, library, store, parser, "take the coke from the sink to the desk")
    assert world.place == "desk" and world.held == {"coke": "Robin"}  # brought here
    world.go_to("designated_start", token=None)  # the parent goes back: Robin leaves it
    assert _coke(world).location == "desk" and world.held == {}
    world.place = "desk"
    assert ("coke", "desk") in {(o.name, o.location) for o in world.scan(token=None).objects}


def test_a_helper_brings_the_object_to_the_operator(arena, make_house, library, store, parser):
    world = make_house(location="counter")
    _serve(world, arena, library, store, parser, "bring me the coke from the sink")
    assert world.held == {"coke": OPERATOR}
    assert world.place == "designated_start"
    world.place = "sink"
    assert "coke" not in {o.name for o in world.scan(token=None).objects}


def test_an_unhelpful_person_carries_nothing(arena, make_house, library, store, parser):
    world = make_house(location="counter", helpful=False)
    _serve(world, arena, library, store, parser, "bring me the coke from the sink")
    assert world.held == {} and _coke(world).location == "sink"


def test_the_operator_carries_to_the_person_named(arena, make_house, library, store, parser):
    world = make_house(replies=["yes"])
    _serve(world, arena, library, store, parser, "bring the coke to james at the bed")
    assert world.held == {"coke": "James"}


def test_the_operator_puts_their_own_object_on_the_destination(arena, make_house, library,
                                                               store, parser):
    world = make_house(replies=["yes"])
    _serve(world, arena, library, store, parser, "put this object on the desk")
    assert world.operator_at == "desk" and world.held == {OPERATOR_OBJECT: OPERATOR}
    world.go_to("designated_start", token=None)
    assert world.operator_object_at == "desk" and OPERATOR_OBJECT not in world.held


def test_named_object_is_the_last_one_named(arena):
    assert named_object(arena, ["I found the coke.", "Would you pick up the apple here?"]) \
        == "apple"
    assert named_object(arena, ["Where is the grape juice?"]) == "grape juice"
    assert named_object(arena, ["Would you follow me?"]) is None


TRUTH = Truth(objects={}, categories={}, shapes={}, rooms={"couch": "living room"},
              people=(PersonTruth("Robin", "couch", "living room", "female", "sitting", None),))


def test_the_operator_answers_where_and_where_to(arena):
    frame = Frame(frame="guidenothing", raw="guide robin", parameters={"name": "robin"})
    replies, judged = operator_answers(arena, frame, TRUTH)
    goal = judged.parameters["destination"]
    assert replies == ["the couch", f"the {goal}"]
    assert judged.parameters["beacon"] == "couch"
    assert arena.location(goal).beacon and arena.location(goal).room != "living room"
    assert operator_answers(arena, frame, TRUTH) == (replies, judged)  # the same each time
    assert operator_answers(arena, Frame(frame="placeobj", raw="", parameters={}), TRUTH)[0] \
        == ["yes"]
    stranger = Frame(frame="guidenostart", raw="", parameters={"name": "mary",
                                                               "destination": "bed"})
    assert operator_answers(arena, stranger, TRUTH)[0] == []  # nobody tells: the stuck case
    assert operator_answers(arena, Frame(frame="findobjcat", raw="", parameters={}),
                            TRUTH)[0] == []


class _Seen:
    """What the scripted operator watches of a robot."""

    def __init__(self, commands):
        self.operator, self.said, self.trace, self.scans, self.shown = commands, [], [], 0, ()


def test_the_operator_ends_a_run_only_when_its_commands_were_all_taken():
    from sim_robots.tasks.gpsr.episode import MARK, NEXT, Operator
    robot, marks = _Seen(["find the apple in the kitchen", "count the fruits on the counter"]), []
    operator = Operator(robot, executor=None, stuck_after=5.0, stops=[], marks=marks)
    assert operator.expected == 2
    robot.said.append(NEXT[0] + ", and ...")
    robot.operator.pop(0)
    marks.append((0, None))
    robot.said += [MARK + "1) ...", NEXT[0] + ", and ..."]
    robot.operator.pop(0)  # the robot took the last command, and has not said it takes it yet
    assert not operator.none_left()
    marks.append((3, None))
    robot.said += [MARK + "2) ...", "The task is done.", NEXT[0] + ", and ..."]
    assert operator.none_left()
    full = Operator(_Seen(["a", "b", "c", "d"]), executor=None, stuck_after=5.0, stops=[],
                    marks=[])
    assert full.expected == 3 and not full.none_left()  # the parent ends a run of three itself


def test_the_object_goes_to_the_person_the_robot_describes(arena, make_house, library, store,
                                                          parser):
    from sim_robots.tasks.gpsr.fake_world import FakePerson
    world = make_house(replies=["yes"])
    world.people.insert(0, FakePerson("Jennifer", "female", "bookcase", gesture=None))
    _serve(world, arena, library, store, parser,
           "bring the coke to the waving person in the living room")
    assert world.held == {"coke": "Robin"}  # not Jennifer, the first one there
