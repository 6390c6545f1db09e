; b2 and b3 must go, b1 stays: b2 and b3 are interchangeable, b1 is not;
; so are the two grippers
(define (problem gripper-two-of-three) (:domain gripper)
  (:objects rooma roomb - room b1 b2 b3 - ball left right - gripper)
  (:init (at-robby rooma) (at b1 rooma) (at b2 rooma) (at b3 rooma) (free left) (free right))
  (:goal (and (at b2 roomb) (at b3 roomb))))
