; From 1 rad at rest the pendulum passes -0.5 rad after about 1 s.
(define (problem pendulum1) (:domain pendulum)
(:init (= (angle) 1) (= (omega) 0))
(:goal (caught)))
