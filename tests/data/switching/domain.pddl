; A fluent carried across the bound between two regions by the regions' own
; processes: one switches off and the other on where the flow reaches the bound,
; with no happening there (the shape of zermelo's regions).
(define (domain switching)
  (:types region)
  (:functions (y) (low ?r - region) (high ?r - region) (speed ?r - region))
  (:process move
    :parameters (?r - region)
    :precondition (and (> (y) (low ?r)) (<= (y) (high ?r)))
    :effect (increase (y) (* #t (speed ?r))))
  (:action stop :parameters () :precondition () :effect ()))
