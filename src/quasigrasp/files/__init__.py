"""Files: what the program reads and writes, and the one mapping of their faults to errors.

* :mod:`.grasp_file` - grasp files (JSON or YAML) and their dictionary form (README, "Grasp files");
* :mod:`.hand_section` - the hand and palm of grasp files and scene files (one schema);
* :mod:`.scene_file` - scene files of the simulator (``docs/scenes.md``);
* :mod:`.batch_records` - batch files (JSON lines or one JSON list), streamed chunk by chunk;
* :mod:`.grasp_columns` - a chunk of records as arrays, checked per shape at once;
* :mod:`.parquet` - grasps in Parquet (the schema, ``write_parquet``, reading in row groups);
* :mod:`.batch_output` - batch results as JSON lines or Parquet, committed a chunk at a time;
* :mod:`.object_section` - the object of a grasp file (polygon, polyhedron, mesh) and fingertips;
* :mod:`.examples` - ``example:NAME``: the example files shipped in the package;
* :mod:`.json_input` - reading a file and parsing JSON: every unreadable file, bad UTF-8 or
  malformed JSON becomes one :class:`~quasigrasp.validation.GraspInputError`, the same way
  for all of the above.

Nothing is imported here, so that reading a grasp file does not load the simulator.
"""
