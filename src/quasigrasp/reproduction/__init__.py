"""The paper's reproduction (Trinkle 1992): its worked examples, its timing experiment and its
simulation study, each beside the printed values (``quasigrasp paper``, ``bench``, ``study``).

* :mod:`.paper` - Examples 1 and 2 (Tables I and II), Figs. 4 and 5, as data and computations;
* :mod:`.experiment_draw` - the random planar grasps of the timing experiment;
* :mod:`.experiment` - the timing experiment (end of Section II), reproduced and beaten;
* :mod:`.study` - the simulation study on random convex polygons (Section IV-B);
* :mod:`.examples` - the example grasp files it runs, shipped as package data.

Nothing is imported here: ``import quasigrasp.reproduction.paper`` loads only what it needs.
"""
