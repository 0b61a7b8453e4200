"""rosbag2 input and output with the ``rosbags`` library (no ROS install needed).

:mod:`.messages` builds Jazzy message objects from plain values, :mod:`.writer`
writes them to an MCAP (or sqlite3) bag in any order, :mod:`.simulation_bag` writes a
simulated drive (:mod:`tire_eucb.simulation`) with its truth topics, :mod:`.reader`
streams a bag's inputs and truth, the inputs decoded by :mod:`.input_cdr`.
"""
