"""Files: what the program reads and writes, and the one mapping of their faults to errors.

* :mod:`.grasp_file` - grasp files (JSON or YAML) and their dictionary form (README, "Grasp files");
* :mod:`.hand_section` - the hand and palm of grasp files and scene files (one schema);
* :mod:`.scene_file` - scene files of the simulator (``docs/scenes.md``);
* :mod:`.batch_records` - batch files (JSON lines or one JSON list), record by record;
* :mod:`.json_input` - reading a file and parsing JSON: every unreadable file, bad UTF-8 or
  malformed JSON becomes one :class:`~quasigrasp.validation.GraspInputError`, the same way
  for all of the above.

Nothing is imported here, so that reading a grasp file does not load the simulator.
"""
