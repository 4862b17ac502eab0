; 4 blocks. Written by data/worlds/ppddl_problems.py.
(define (problem exploding-blocksworld-p02)
  (:domain exploding-blocksworld)
  (:objects b1 b2 b3 b4 - block)
  (:init
    (hand-empty) (on-table b2) (clear b2) (on-table b3) (on b1 b3) (on b4 b1) (clear b4))
  (:goal (and (on b3 b1)))
  (:goal-reward 1)
  (:metric maximize (reward)))
