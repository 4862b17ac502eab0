; 3 blocks. Written by data/worlds/ppddl_problems.py.
(define (problem exploding-blocksworld-p01)
  (:domain exploding-blocksworld)
  (:objects b1 b2 b3 - block)
  (:init
    (hand-empty) (on-table b2) (on b3 b2) (clear b3) (on-table b1) (clear b1))
  (:goal (and (on b2 b3) (on b1 b2)))
  (:goal-reward 1)
  (:metric maximize (reward)))
