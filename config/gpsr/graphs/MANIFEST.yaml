# The GPSR task's own graphs (ours, not the thesis's), beside the thesis listings of
# config/graphs/thesis/ (which the store layers over this directory). Per file: origin (ours),
# title (the task in the listings' caption style: the robot says it when it repeats a command),
# primitives (sorted distinct pids; the halt condition Stop Subtask is the store's, as for every
# subtask graph), and ours (the primitives that are not the thesis's).
listings:
  - file: follow.listing
    origin: ours
    title: "TAIG for \"Follow a Person from a Beacon to a Destination\" (\"follow\") GPSR Subtask."
    why: "The thesis lists following people as a GPSR ability and gives \"follow robert from the bed to the corridor\" (Fig. 4.3) but prints no listing. Written after E.17 (guide): the robot goes to the beacon, finds the person, asks them to walk ahead (\"I will follow you\"), follows them with the camera keeping a distance (follow_person), checks they stopped at the destination (person_followed), and reports to the operator."
    primitives: [begin_frame_listen, find_any_person, follow_person, go_to_location, helper_response_heard, person_followed, person_found, positive_response, queue_subtask_statement, say, say_with_args]
    ours: [follow_person, person_followed]
  - file: gpsr_not_served.yaml
    origin: ours
    why: "What the robot says of a command it cannot serve (load_gpsr_by_frame queues it)."
    primitives: [say_with_args]
    ours: []
