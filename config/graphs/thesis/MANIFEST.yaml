# Thesis graph listings (Listings 4.2, 4.3 and Appendix E) transcribed into the listing format.
# Per file: nodes = number of nodes excluding START GRAPH, END GRAPH and the HALT CONDITION line
# (IF/ELSE/END IF/WHILE/END LOOP lines count); primitives = sorted distinct pids used, the halt
# condition's included; conditions = the pids used as IF/WHILE/halt conditions; complete = false
# when the seed's extraction lost part of the listing; reconstructed = the nodes that the seed
# lost and that were rebuilt from sibling listings (their strings are ours, not the thesis's).
# Strings keep the thesis's wording; repairs = the typos repaired because they change what the
# robot says or read badly (unfilled templates, split or swapped letters), each as printed -> here.
# ours: nodes of our own added to a printed listing (marked OURS in its file) and why.
# spoken: what the robot's words get when spoken, after the listings' strings (not a change of a
# file: sim_robots/tasks/gpsr/words.py and primitives.fill_template apply it to every graph).
listings:
  - listing: "4.2"
    title: "TAIG for GPSR"
    file: gpsr.listing
    nodes: 20
    halt_condition: false
    complete: true
    primitives: [begin_frame_listen, clear_subtask_statement, counter_less, frame_heard, go_to_location, inc_counter, load_gpsr_by_frame, match_frame, queue_subtask_statement, run_ig, sa_frame, say, say_with_args, set_counter]
    conditions: [counter_less, frame_heard]
    notes:
      - "clear_subtask_statement is printed in the listing; Figure 4.4 and Appendix F name the primitive clear_subtask_info."
  - listing: "4.3"
    title: "The complete TAIG for \"Deliver Object From\" (\"deliverobjfrom\") GPSR Subtask."
    file: deliverobjfrom.listing
    nodes: 50
    halt_condition: true
    complete: true
    repairs:
      - "The node say ``I see a person here. Excuse me, the person wearing a %s ...'' is say_with_args: as printed the robot said its five %s aloud (the say_args queued then, shirt, object, placement, name and beacon, fit them)."
      - "``at the %s. but I couldn't'' -> ``at the %s, but I couldn't'' (a sentence broken at a full stop before ``but''; issue 23)"
    primitives: [approach_obj, begin_qframe_listen, button_is_pressed, catobj_found, find_person_in_place, go_to_location, helper_response_heard, init_head, person_found, point, positive_response, put_down_arm, queue_subtask_statement, say, say_with_args, search_for_catobj, set_helper_info, set_say_args_deliver_obj_from]
    conditions: [button_is_pressed, catobj_found, helper_response_heard, person_found, positive_response]
    notes:
      - "The thesis prints the halt condition after END GRAPH; here it follows START GRAPH."
      - "The seed garbles the middle into running text; nesting rebuilt from the branch contents (same shape as E.4 and E.15)."
      - "begin_qframe_listen is printed here (Figure 4.5 and Appendix F list begin_frame_listen)."
      - "button_is_pressed is listed in Figure 4.5 (condition), not in Appendix F."
      - "Kept as printed: location ``Designated_start'' with a capital D."
  - listing: "E.1"
    title: "TAIG for \"Discover the Name of a Person in a Location and Report it\" (\"nameperson\") GPSR Subtask."
    file: nameperson.listing
    nodes: 23
    halt_condition: false
    complete: true
    repairs:
      - "``nice to met you'' -> ``nice to meet you''"
    primitives: [begin_frame_listen, find_any_person, frame_heard, go_to_location, learn_name_from_frame, person_found, queue_subtask_statement, say, say_with_args]
    conditions: [frame_heard, person_found]
  - listing: "E.2"
    title: "TAIG for \"Go to a Location and say Something to a Person\" (\"talk-nameplace\") GPSR Subtask."
    file: talk_nameplace.listing
    nodes: 24
    halt_condition: false
    complete: true
    repairs:
      - "``Iam'' -> ``I am''"
    primitives: [answer_question_gpsr, begin_frame_listen, find_any_person, frame_heard, go_to_location, is_answer_question_gpsr, person_found, queue_subtask_statement, sa_question_gpsr, say, say_with_args, set_answer_gpsr]
    conditions: [frame_heard, is_answer_question_gpsr, person_found]
    notes:
      - "As printed, IF person_found has no ELSE and ends with say ``I did not find anyone. The task is done.''."
  - listing: "E.3"
    title: "TAIG for \"Find a Person of a Certain Attribute at a Location and say Something\" (\"talkggpplace\") GPSR Subtask."
    file: talkggpplace.listing
    nodes: 25
    halt_condition: false
    complete: true
    primitives: [begin_frame_listen, find_any_person, frame_heard, go_to_location, is_answer_question_gpsr, person_of_interest_found, queue_subtask_statement, sa_question_gpsr, say, say_with_args, set_answer_gpsr]
    conditions: [frame_heard, is_answer_question_gpsr, person_of_interest_found]
    notes:
      - "Kept as printed: begin_frame_listen ``predfined'' and go_to_location ``The task is done.''."
  - listing: "E.4"
    title: "TAIG for \"Bring an object from a location.\" (\"retrieveobjfrom\") GPSR Subtask."
    file: retrieveobjfrom.listing
    nodes: 37
    halt_condition: false
    complete: true
    repairs:
      - "``I am looking for %. I am in %s now.'' -> ``I am looking for %s. I am in %s now.'' (the thesis's unfilled template: the object was never said and the place took its argument)"
      - "``helpl'' -> ``help'', ``teh'' -> ``the'', ``wehre'' -> ``where''"
    primitives: [approach_obj, begin_frame_listen, catobj_found, find_person_in_place, go_to_location, helper_response_heard, init_head, person_found, point, positive_response, put_down_arm, queue_subtask_statement, say, say_with_args, search_for_catobj, set_helper_info]
    conditions: [catobj_found, helper_response_heard, person_found, positive_response]
    notes:
      - "The seed's tail is a garbled LaTeX array with five END IF lines for three IFs and the pid before ``Ok. Thanks for letting me know.'' lost; rebuilt as say with three END IFs (same shape as E.15)."
  - listing: "E.5"
    title: "TAIG for \"Find an object in a room.\" (\"findobjcat\") GPSR Subtask."
    file: findobjcat.listing
    nodes: 26
    halt_condition: false
    complete: true
    reconstructed: "The ELSE branch of IF catobj_found and the closing END IF (6 nodes): say_with_args, put_down_arm, init_head, go_to_location ``designated_start'', say_with_args."
    repairs:
      - "``int he'' -> ``in the''"
      - "``theh category'' -> ``the category''"
    primitives: [catobj_found, go_to_location, init_head, is_cat, put_down_arm, queue_subtask_statement, say_with_args, search_for_catobj]
    conditions: [catobj_found, is_cat]
    notes:
      - "REPAIRED: the seed's extraction stops after the inner END IF (page break). The not-found branch is rebuilt after the sibling listings' not-found branches (E.4, E.6, E.8)."
      - "is_cat is not listed in Appendix F."
  - listing: "E.6"
    title: "TAIG for \"Report Which Object or Object-in-a-Category has a Certain Property at a Location\" (\"findobjcatextreme\") GPSR Subtask."
    file: findobjcatextreme.listing
    nodes: 14
    halt_condition: false
    complete: true
    primitives: [found_objcat_extreme, go_to_location, queue_subtask_statement, say, say_with_args, search_extreme_objcat]
    conditions: [found_objcat_extreme]
  - listing: "E.7"
    title: "TAIG for \"Find Three Objects or Categories of Objects of a Certain Nature at a Certain Location\" (\"findthreecatextreme\") GPSR Subtask."
    file: findthreecatextreme.listing
    nodes: 14
    halt_condition: false
    complete: true
    primitives: [found_objcat_extreme, go_to_location, queue_subtask_statement, say, say_with_args, search_extreme_objcat]
    conditions: [found_objcat_extreme]
  - listing: "E.8"
    title: "TAIG for \"Find a Person of a Certain Attribute in a Room\" (\"find_person_attr\") GPSR Subtask."
    file: find_person_attr.listing
    nodes: 14
    halt_condition: false
    complete: true
    primitives: [find_any_person, go_to_location, person_of_interest_found, queue_subtask_statement, say_with_args]
    conditions: [person_of_interest_found]
  - listing: "E.9"
    title: "TAIG for \"Report how many people in a room satisfy certain criteria.\" (\"countgp\") GPSR Subtask."
    file: countgp.listing
    nodes: 8
    halt_condition: false
    complete: true
    reconstructed: "The first six nodes (queue_subtask_statement .. init_head); the seed keeps only the last two, go_to_location ``designated_start'' and say_with_args ``I have found %s who are %s in the %s.''."
    primitives: [count_ppl_with_attr, go_to_location, init_head, queue_subtask_statement, say_with_args]
    conditions: []
    notes:
      - "REPAIRED: the seed's extraction runs the last two nodes into the E.10 caption and loses the rest. The graph is rebuilt after E.14 (count_objcat) with Appendix F's count_ppl_with_attr (Count People With Attribute)."
  - listing: "E.10"
    title: "TAIG for \"Take an Object From You, and Deliver It to a Location\" (\"placeobj\") GPSR Subtask."
    file: placeobj.listing
    nodes: 31
    halt_condition: false
    complete: true
    repairs:
      - "``brining'' -> ``bringing'', ``ehlp'' -> ``help'', ``Thank ou'' -> ``Thank you''"
    primitives: [begin_frame_listen, find_person_in_place, go_to_location, helper_response_heard, person_found, positive_response, queue_subtask_statement, say, say_with_args, set_helper_info]
    conditions: [helper_response_heard, person_found, positive_response]
    notes:
      - "Kept as printed: the last node, say ``I could not find anyone to help me take the %s to the %s. Sorry.'', says its %s aloud (the say_args queued then, the helper's shirt first, would not fill it right)."
      - "The seed shows two END IF lines for three IFs; the ELSE is taken as the inner IF positive_response's (its nodes answer a refusal) and one END IF is added to close IF person_found."
  - listing: "E.11"
    title: "TAIG for \"Find an Object in a Location, and Take it to Another Location\" (\"takeplaceobj\") GPSR Subtask."
    file: takeplaceobj.listing
    nodes: 35
    halt_condition: false
    complete: true
    repairs:
      - "``tha tno one'' -> ``that no one''"
    primitives: [begin_frame_listen, catobj_found, find_person_in_place, go_to_location, helper_response_heard, init_head, person_found, positive_response, put_down_arm, queue_subtask_statement, say, say_with_args, search_for_catobj, set_helper_info]
    conditions: [catobj_found, helper_response_heard, person_found, positive_response]
  - listing: "E.12"
    title: "TAIG for \"Find a person at a location, and report back regarding one of their attributes.\" (\"ngpperson\") GPSR Subtask."
    file: ngpperson.listing
    nodes: 33
    halt_condition: false
    complete: true
    repairs:
      - "``going to a report a person's'' -> ``going to report a person's''"
    primitives: [begin_frame_listen, find_person_in_place, frame_heard, go_to_location, human_attr_found, is_report_name, learn_name_from_frame, person_found, queue_subtask_statement, report_human_attr, say, say_with_args]
    conditions: [frame_heard, human_attr_found, is_report_name, person_found]
    notes:
      - "report_human_attr is printed in the listing; Appendix F names the primitive report_human_attribute."
  - listing: "E.13"
    title: "TAIG for \"Find three objects of a certain category in a room.\" (\"find-threecat\") GPSR Subtask."
    file: find_threecat.listing
    nodes: 8
    halt_condition: false
    complete: true
    primitives: [count_objcats, go_to_location, queue_subtask_statement, say_with_args]
    conditions: []
  - listing: "E.14"
    title: "TAIG for \"Count how many of an object or category there are.\" (\"count_objcat\") GPSR Subtask."
    file: count_objcat.listing
    nodes: 9
    halt_condition: false
    complete: true
    primitives: [count_objcats, go_to_location, init_head, queue_subtask_statement, say_with_args]
    conditions: []
  - listing: "E.15"
    title: "TAIG for \"Get the Object at the Default Location (Not Given Location to Search For)\" (\"retrieveobj\") GPSR Subtask."
    file: retrieveobj.listing
    nodes: 40
    halt_condition: false
    complete: true
    primitives: [approach_obj, begin_frame_listen, catobj_found, find_person_in_place, get_obj_loc, go_to_location, helper_response_heard, init_head, person_found, point, positive_response, put_down_arm, queue_subtask_statement, say, say_with_args, search_for_catobj, set_helper_info]
    conditions: [catobj_found, helper_response_heard, person_found, positive_response]
    notes:
      - "get_obj_loc is not listed in Appendix F."
  - listing: "E.16"
    title: "TAIG for \"Take the Object and Deliver It to a Person at a Beacon\" (\"deliverobjname\") GPSR Subtask."
    file: deliverobjname.listing
    nodes: 22
    halt_condition: false
    complete: true
    repairs:
      - "``find % and deliver the %s and the %s'' -> ``find %s and deliver the %s at the %s'' (the thesis's unfilled template)"
      - "``the task is done. Thank you'' -> ``The task is done. Thank you'' (a sentence spoken without its capital; issue 23)"
    primitives: [begin_frame_listen, find_any_person, go_to_location, helper_response_heard, person_found, positive_response, queue_subtask_statement, say, say_with_args]
    conditions: [helper_response_heard, person_found, positive_response]
    notes:
      - "find_any_person is printed without arguments here (elsewhere [None, None])."
  - listing: "E.17"
    title: "TAIG for \"Meet a Person at a Beacon, and Guide Them To Another Beacon\" (\"guide\") GPSR Subtask."
    file: guide.listing
    nodes: 35
    halt_condition: false
    complete: true
    repairs:
      - "``cannto'' -> ``cannot'', ``wil lreturn'' -> ``will return''"
    primitives: [begin_frame_listen, find_any_person, go_to_location, helper_response_heard, look_for_companion, person_followed, person_found, positive_response, queue_subtask_statement, say, say_with_args]
    conditions: [helper_response_heard, person_followed, person_found, positive_response]
    ours:
      nodes: [look_for_companion, "IF person_followed", ELSE, END IF]
      why: "Ours, not the thesis's (issue 23): after the move to the destination the robot looks with its camera for the person it guided (look_for_companion) and says they came along only when it sees them (IF person_followed); else it says they did not come along (ELSE branch, our string). As printed, the listing said \"We have reached our destination\" with nobody checked."
  - listing: "E.18"
    title: "TAIG for \"Meet a Person and Guide Them (When Locations are not Initially Specified)\" (\"guidenothing\") GPSR Subtask."
    file: guidenothing.listing
    nodes: 43
    halt_condition: false
    complete: true
    primitives: [add_location, begin_frame_listen, find_person_in_place, frame_heard, go_to_location, look_for_companion, person_followed, person_found, positive_response, queue_subtask_statement, say, say_with_args]
    conditions: [frame_heard, person_followed, person_found, positive_response]
    ours:
      nodes: [look_for_companion, "IF person_followed", ELSE, END IF]
      why: "Ours, not the thesis's (issue 23): after the move to the destination the robot looks with its camera for the person it guided (look_for_companion) and says they came along only when it sees them (IF person_followed); else it says they did not come along (ELSE branch, our string). As printed, the listing said \"We have reached our destination\" with nobody checked."
  - listing: "E.19"
    title: "TAIG for \"Guide a Person to Somewhere, Knowing Where They are to Go But Not Where They Start\" (\"guidenostart\") GPSR Subtask."
    file: guidenostart.listing
    nodes: 37
    halt_condition: false
    complete: true
    reconstructed: "From the inner ELSE's say to END GRAPH (8 nodes): the say ``Alright. Thanks for letting me know. I will go back now.'', go_to_location ``designated_start'', END IF, the ELSE of IF person_found (say, go_to_location, say_with_args) and END IF."
    repairs:
      - "``FOr example'' -> ``For example''"
    primitives: [add_location, begin_frame_listen, find_person_in_place, frame_heard, go_to_location, look_for_companion, person_followed, person_found, positive_response, queue_subtask_statement, say, say_with_args]
    conditions: [frame_heard, person_followed, person_found, positive_response]
    notes:
      - "REPAIRED: the seed's extraction stops in the middle of the inner ELSE's say string (page break); the tail is rebuilt from E.18 (guidenothing), which this listing follows node for node up to the break."
      - "Extraction artifacts fixed: sav -> say, vesno -> yesno."
    ours:
      nodes: [look_for_companion, "IF person_followed", ELSE, END IF]
      why: "Ours, not the thesis's (issue 23): after the move to the destination the robot looks with its camera for the person it guided (look_for_companion) and says they came along only when it sees them (IF person_followed); else it says they did not come along (ELSE branch, our string). As printed, the listing said \"We have reached our destination\" with nobody checked."
  - listing: "E.20"
    title: "TAIG for \"Meet a Person at a Beacon and Guide, not Told to Where to Guide\" (\"guidenoend\") GPSR Subtask."
    file: guidenoend.listing
    nodes: 37
    halt_condition: false
    complete: true
    repairs:
      - "``i will go back'' -> ``I will go back''"
      - "``I did not find %s and the %s'' -> ``I did not find %s at the %s'' (the name and the beacon fill it: ``and'' for ``at''; issue 23)"
    primitives: [add_location, begin_frame_listen, find_person_in_place, frame_heard, go_to_location, look_for_companion, person_followed, person_found, positive_response, queue_subtask_statement, say, say_with_args]
    conditions: [frame_heard, person_followed, person_found, positive_response]
    notes:
      - "The seed ends with three END IF lines for two IFs; the surplus END IF is dropped."
    ours:
      nodes: [look_for_companion, "IF person_followed", ELSE, END IF]
      why: "Ours, not the thesis's (issue 23): after the move to the destination the robot looks with its camera for the person it guided (look_for_companion) and says they came along only when it sees them (IF person_followed); else it says they did not come along (ELSE branch, our string). As printed, the listing said \"We have reached our destination\" with nobody checked."
  - listing: "E.21"
    title: "TAIG for \"Take the object and deliver it to a person with a certain gesture in a room.\" (\"deliverobjgesture\") GPSR Subtask."
    file: deliverobjgesture.listing
    nodes: 22
    halt_condition: false
    complete: true
    repairs:
      - "``deliver th %s'' -> ``deliver the %s'', ``becaue'' -> ``because''"
    primitives: [begin_frame_listen, find_any_person, go_to_location, helper_response_heard, person_of_interest_found, positive_response, queue_subtask_statement, say, say_with_args]
    conditions: [helper_response_heard, person_of_interest_found, positive_response]
    notes:
      - "find_any_person is printed without arguments here (elsewhere [None, None])."
not_transcribed: []
spoken:
  - "A gesture or pose said to the person addressed agrees with them: ``You must be %s'' (deliverobjgesture, deliverobjname, guide, deliverobjfrom) filled with ``raising their left arm'' says ``You must be raising your left arm'' (their -> your, them -> you, they -> you)."
  - "``a'' before a filled word starting with a vowel is ``an'': ``wearing a %s shirt'' with orange says ``wearing an orange shirt''."
  - "``I have found %s who are %s'' (countgp) with one person says ``I have found 1 person who is ...''."
  - "Plurals come from the arena's data (an object's plural attribute), keep a name already plural or uncountable (``crackers'', ``drinks'', ``cutlery''), else the usual English rule: count_objcat's ``I have found %s %s'' never says ``crackerses''."
  - "find_threecat (E.13) names the objects it found: its count's %s is filled ``3 drinks (coke, water and milk)''."
