# The GPSR task's own graphs (ours, not the thesis's), beside the thesis listings of
# config/graphs/thesis/ (which the store layers over this directory). Per file: origin (ours),
# title (the task in the listings' caption style: the robot says it when it repeats a command),
# primitives (sorted distinct pids; the halt condition Stop Subtask is the store's, as for every
# subtask graph), and ours (the primitives that are not the thesis's).
listings:
  - file: follow.listing
    origin: ours
    title: "TAIG for \"Follow a Person from a Beacon to a Destination\" (\"follow\") GPSR Subtask."
    why: "The thesis lists following people as a GPSR ability and gives \"follow robert from the bed to the corridor\" (Fig. 4.3) but prints no listing. Written after E.17 (guide): the robot goes to the beacon, finds the person, asks them to walk ahead (\"I will follow you\"), follows them with the camera keeping a distance (follow_person), checks they stopped at the destination (person_followed), looks with its camera that the person there is the one asked (look_for_companion, then person_followed again: what it says is what it saw), and reports to the operator."
    primitives: [begin_frame_listen, find_any_person, follow_person, go_to_location, helper_response_heard, look_for_companion, person_followed, person_found, positive_response, queue_subtask_statement, say, say_with_args]
    ours: [follow_person, look_for_companion, person_followed]
  - file: gpsr_not_served.yaml
    origin: ours
    why: "What the robot says of a command it cannot serve (load_gpsr_by_frame queues it)."
    primitives: [say_with_args]
    ours: []
  - file: go.listing
    origin: ours
    title: "TAIG for \"Go to a place\" (\"go\") GPSR Subtask."
    why: "The current RoboCup@Home set starts many chained commands with \"go to the kitchen then ...\"; no thesis graph only goes somewhere. The robot stays there: the next step starts from it (sim_robots/tasks/gpsr/frame_plans.py maps the frame kind go onto it)."
    primitives: [go_to_location, queue_subtask_statement, say_with_args]
    ours: []
  - file: meet.listing
    origin: ours
    title: "TAIG for \"Meet a named person at a place\" (\"meet\") GPSR Subtask."
    why: "The current set's \"meet Mary in the bedroom\" (frame kind meet_name, often followed by \"and answer her question\"); no thesis graph meets a person without telling them something. Written after E.5 (talk_nameplace) without the talking."
    primitives: [find_any_person, go_to_location, person_found, queue_subtask_statement, say, say_with_args]
    ours: []
  - file: gpsr_sequence.listing
    origin: ours
    why: "A chained command of the current set is a sequence of frames; load_gpsr_by_frame queues this graph, which queues one subtask graph per step through the same store (frame kinds mapped by frame_plans.py) and stops at the first step that failed, the robot saying why. Kept without the Stop Subtask halt condition (store.py): the button halts the step."
    primitives: [end_step, load_gpsr_by_frame, run_ig, step_left, take_step]
    ours: [end_step, step_left, take_step]
  - file: tellinfo.listing
    origin: ours
    title: "TAIG for \"Tell a person's information to another person\" (\"tellinfo\") GPSR Subtask."
    why: "The current set's \"tell the pose of the person at the couch to the person at the bed\" (frame kind tell_info_to_person); no thesis graph tells what it learned of one person to another. Written after E.8 (ngpperson), the report going to the second person."
    primitives: [find_person_in_place, go_to_location, human_attr_found, person_found, queue_subtask_statement, report_human_attr, say, say_with_args]
    ours: []
