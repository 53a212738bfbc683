"""pyzmq's socket calls as the lockstep loop makes them, every frame.

pyzmq's friendly layer wraps flags and options in enums (SNDMORE | flags on
every part of a send_multipart, RCVMORE read back through the enum), which
costs more than libzmq's own work for a message of a frame's size. The
server and the built-in teams call the backend's methods with plain ints.
"""

from __future__ import annotations

import zmq

get = zmq.backend.Socket.get          # get(socket, option) -> int
send = zmq.backend.Socket.send        # send(socket, data, flags)
recv = zmq.backend.Socket.recv        # recv(socket[, flags]) -> bytes
EVENTS, POLLIN, NOBLOCK, SNDMORE = (int(flag) for flag in (zmq.EVENTS, zmq.POLLIN,
                                                           zmq.NOBLOCK, zmq.SNDMORE))
