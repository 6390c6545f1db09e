% casplan: the domain-independent part of the CASP encoding of a PDDL+ task
% (Balduccini, Magazzeni, Maratea, Leblanc, "PDDL+ Planning via Constraint Answer
% Set Programming", section 3). The task itself is given as facts (written by
% casplan/encode/facts.py and the modules it calls); numeric constraints are
% clingo-lpx theory atoms `&sum{ ... } <= K`, which hold whenever the body of
% their rule holds.
%
% Steps. Step I is a state with a duration: it begins at tstart(I) and ends at
% tend(I). Boolean fluents holds(F,I) are constant within it; a numeric fluent N
% has the value v_initial(N,I) at its beginning and v_final(N,I) at its end.
% Happenings (actions, snap actions of durative actions, events, timed initial
% literals) occur at the end of a step; their effects hold from step I+1 on.
% With the horizon at step T, the state reached after the happenings of step T
% (holds(F,T+1), v_initial(N,T+1)) is where the goal is checked.
%
% Positions. A condition is required at a position of step I: `initial` (the
% beginning of step I), `final` (its end, before the happenings) or `next` (after
% the happenings, the beginning of step I+1).
%
% Program parts, one section each below, in this order (multi-shot grounding:
% the planner grounds base once, state(s) for each new state, step(t) and the
% optional parts of step t for each new step, check(t) for each horizon, and
% expansion(x,i) for each refinement):
%   base            the task's facts, the state at time 0
%   state(s)        what the Boolean fluents of state s enable
%   step(t)         step t: its time, required conditions, durative actions,
%                   invariants, happenings and their effects, continuous
%                   change, and the rule that no step is empty
%   processes(t)    processes and events (must semantics)     } optional: grounded
%   tils(t)         timed initial literals                    } only where the task
%   estim(t)        the estim variant's integer tracking      } has facts for
%   heuristics(t)   clingo's domain heuristic (heur, eager)   } them
%   symmetry(t)     symmetry breaking between interchangeable objects
%   check(t)        the goal and the end of the plan, switched on by the
%                   external atom query(t) while t is the horizon
%   expansion(x,i)  refinement x: a checkpoint inside step i (paper, section 4)
% A statement costs grounding time at every step even where it has no facts:
% the planner grounds this program without the statements whose body needs a
% predicate the task has no facts for (casplan/encode/specialise.py), and that
% is what `casplan encode` prints (`casplan encode --full`: all of it).
%
% Glossary. Arguments: A an action, D a durative action, P a process, E an
% event, H a happening (A, start(D), end(D), E, til(K)), S a source of
% continuous change (D or P) or a start step, X a process or event (or a flow
% context, or a refinement, where said), F an atom (Boolean fluent), N and M
% numeric fluents, O an object, R a resource; C a condition, K a disjunct (or a
% timed literal, or a number of copies), J a half-space of a numeric condition,
% L a linear constraint, W a position; t, s, I step and state numbers; P/Q and
% R/S rationals given as numerator and denominator.
%
% The task (facts):
%   init(F)                  F holds initially
%   numeric(N)               N is a numeric fluent
%   init_value(N,P,Q)        N is P/Q initially
%   uninitialised(N)         N has no initial value (undefined until assigned)
%   action(A)                A is an instantaneous action
%   durative(D)              D is a durative action (happenings start(D), end(D))
%   overlaps(D)              copies of D may be in progress at once
%                            (casplan/encode/overlap.py)
%   max_copies(D,M)          at most M copies of D at once
%   duration(D,L)            D's duration constraint: L over ?duration (the
%                            time from its start to its end) and the fluents
%                            of the state in which D started
%   process(P), event(E)     P is a process, E an event
%   refires(E)               firing E would start a cascade that fires it again
%                            at once (casplan/encode/cascades.py)
%   til(K,P,Q)               timed initial literal K happens at time P/Q
%   pre(H,C)                 H requires C at the end of its step
%   over_all(D,C)            C holds throughout while D is in progress
%   invariant(C), goal(C)    C holds in every state; C holds at the end
%   add(H,F), del(H,F)       H makes F true, false
%   effect(H,N,X)            H sets N to the linear expression X of the fluents
%                            before it: effect_const(X,R,S) (R/S) plus the sum
%                            of effect_coef(X,M,P,Q) (P/Q times M)
%   separation(P,Q)          least duration of a step with planned happenings
%                            (VAL's tolerance: it then sees them as distinct)
%   idle_tail                plans may end before the last step (idle steps)
%   end_by_waiting           (external) the plan may end by waiting after its
%                            last happening
%   eager                    non-linear change: try happenings first
% Conditions (casplan/encode/conditions.py):
%   cond(C)                  C is a condition in disjunctive normal form
%   disj(C,K)                K is one of C's disjuncts
%   pos(C,K,F), neg(C,K,F)   disjunct K needs F true, false
%   num(C,K,L)               disjunct K needs the linear constraint L
%   lin(L,Op,R,S)            L is  sum{ coef(L,N,P,Q): P/Q*N } Op R/S, Op in
%                            le, ge, eq
%   coef(L,N,P,Q)            N's coefficient in L is P/Q
%   must(X,C)                the Boolean part of process or event X's condition
%                            is C (one disjunct, K = 1)
%   numcond(X,J,L,Lc)        half-space J of X's numeric condition holds: as L
%                            at the beginning of a step, as its closure Lc at
%                            the end
%   falsifier(X,J,L,Lc)      the same for its negation
%   falsifier_exact(X,J,L)   its negation without the validator's slack
%   open_true(X,J,S)         exact semantics: J is strict, S the same comparison
%                            of the sum of a step's end values with twice its
%                            bound; open_false(X,J,S): likewise its negation
%   edge(X,J,L,F)            half-space J holds (L), is false (F), closed at
%                            its bound without the slack
% Continuous change (casplan/encode/flows.py):
%   changes(S,N)             source S changes N while active
%   rate(S,N,P,Q)            at the constant rate P/Q
%   rate_scale(N,L)          every source of N has a constant rate, L times
%                            each of them an integer
%   lrate(S,N,L)             at a rate linear in tracked fluents (estim):
%                            (lrate_const(S,N,C) + the sum of
%                            lrate_coef(S,N,M,C) times val(M,t,V)) / L
%   ratio(S,N,M,P,Q)         S's contribution to N is P/Q times that to M
%   flow(S,N,X)              S's contribution to N is the integral along the
%                            flows of context X (the non-linear theory,
%                            casplan/solve/nonlinear.py), which applies where
%                            the sources flow_in(X,S) are active, flow_out(X,S)
%                            are not, flow_copies(X,S,K) with K copies
% Happenings that interfere (casplan/encode/interference.py):
%   mutex(H1,H2)             H1 and H2 never in one step
%   side(R,H,a), side(R,H,b) H is on side a, b of resource R: no step has
%                            happenings on both sides of a resource
%   both(R,H)                H is on both sides of R: alone on R in its step
% Variants and symmetry (casplan/encode/variants.py, symmetry.py):
%   scale(N,D)               estim tracks N as the integer D*N, val(N,I,V) in
%                            state I; set(H,N,V) and change(H,N,V) are H's
%                            effect on it, test(L,N,Op,B) the comparison L of it
%                            with the integer B
%   landmark(H)              heur: every plan needs H
%   precedes(O1,O2)          O1 and O2 are interchangeable; mentions(H,O): H
%                            uses O
% Refinements (casplan/encode/expansion.py):
%   checkpoint(x,C,S,P,Q)    C holds at fraction P/Q of step i where source S
%                            (or `invariant`) applies
%   checkpoint_must(x,X,P,Q) there, X's numeric conditions as the must
%                            semantics chose them in step i
%
% Derived (the answer; occurs/2, active/2, inflow/2 and ends/3 are shown):
%   holds(F,I)               F is true in state I
%   occurs(H,t)              H happens at the end of step t
%   active(S,t)              S (a process, or a durative action in progress)
%                            is active throughout step t
%   inprogr(D,S,t)           the copy of D started at step S is in progress in
%                            step t; open(D,S,t): still after step t; ends(D,S,t):
%                            it ends at step t
%   copies(S,t,K)            S is active in step t with K copies
%   pending(K,t)             timed literal K has not happened before step t
%   undefined(N,I)           N has no value in state I; assigned(N,t): an
%                            effect of step t gives it one; written(N,t): an
%                            effect of step t changes N
%   enabled(X,s), blocked(X,s)  the Boolean part of X's condition holds, does
%                            not hold, in state s
%   require(C,W,t)           C is required at position W of step t;
%                            chosen(C,K,W,t): by its disjunct K
%   need(L,W,t)              the linear constraint L holds at position W of t
%   at(W,t,I)                position W of step t is in state I
%   var_at(W,t,N,V)          the theory variable V is N's value there
%   is_false(X,J,t)          half-space J of X's condition is false throughout
%                            step t, so X is not active (does not fire) there
%   stopped(P,t)             P stopped by itself at the beginning of step t
%   started(P,t)             a flow started P at the beginning of step t
%   triggered(E,J,t)         E fires at the end of step t, its half-space J
%                            having been false until then
%   moves(X,J,t)             a fluent of half-space J of X changes along step t
%   final_false(E,J,t)       after the last happening E stays off by half-space J
%   end_sum(S,t)             the sum of step t's end values meets S (open_true)
%   zero(t)                  step t takes no time
%   planned(t)               an action, snap action or timed literal in step t
%   happened(t)              step t ends with a happening
%   switched(t)              a process starts or stops at the beginning of t
%   settled(t)               the plan may end after step t
%   idle(t)                  step t is after the end of the plan
%   deleted(F,t)             a happening of step t deletes F
%   busy(R,a,t), busy(R,b,t) a happening of step t is on that side of R
%   crowded(R,t)             several happenings of step t use R
%   ab(N,t)                  an active source changes N in step t (abnormal: no
%                            inertia)
%   net_rate(N,t,K)          N's net rate in step t is K / rate_scale
%   factor(S,N,t,K)          the numerator of S's lrate for N in step t
%   inflow(X,t)              flow context X applies in step t
%   used(O,t), used_by(O,t)  an object used in step t, by step t
%   (expansion)              require_at, chosen_at, need_at, fraction, watched,
%                            at_contrib, constant_rate, inflow_at: as above, at
%                            the checkpoint of refinement x
% Theory variables: tstart(t), tend(t); v_initial(N,t), v_final(N,t);
% v(contrib(N,S),t), S's contribution to N over step t; v_at(N,x) and
% v(contrib(N,S),at(x)) at a checkpoint.
%
% An equality on a single variable is written as two inequalities throughout:
% clingo-lpx (1.3) can lose a bound that fixes a variable (=) on backtracking
% when that variable has other bounds, and so report no plan where there is one;
% the two bounds are kept.

% ================================================================== base
#program base.
#show occurs/2.
#show active/2.
#show inflow/2.
#show ends/3.

% the state at time 0
holds(F,0) :- init(F).
&sum{ v_initial(N,0) } <= P/Q :- init_value(N,P,Q).
&sum{ v_initial(N,0) } >= P/Q :- init_value(N,P,Q).
&sum{ tstart(0) } <= 0.
&sum{ tstart(0) } >= 0.
pending(K,0) :- til(K,_,_).
undefined(N,0) :- uninitialised(N).
% May the plan end by waiting after its last happening, its last step a wait
% at whose end the goal holds? Under VAL's semantics a plan may not (it ends at
% its last happening), and the planner switches this on only to explain a
% failure (casplan/planner.py); under exact semantics (the reading of ENHSP's
% and Patty's plans) it is a fact.
#external end_by_waiting.


% ================================================================== state(s)
#program state(s).
% The Boolean part of the condition of a process or event holds in state s
% (such conditions are conjunctions: disjunct 1 only).
enabled(X,s) :- must(X,C), not blocked(X,s).
blocked(X,s) :- must(X,C), pos(C,1,F), not holds(F,s).
blocked(X,s) :- must(X,C), neg(C,1,F), holds(F,s).
% a condition that reads an undefined fluent does not trigger (as in VAL)
blocked(X,s) :- numcond(X,_,L,_), coef(L,N,_,_), undefined(N,s).
blocked(X,s) :- numcond(X,_,L,_), coef(L,A,_,_), reads(A,N), undefined(N,s).


% ================================================================== step(t)
#program step(t).
% ------------------------------------------------------------------ time
&sum{ tend(t); -tstart(t) } >= 0.
&sum{ tstart(t); -tend(T0) } = 0 :- T0 = t-1, t > 0.
% zero(t): the step takes no time (events fired by the happenings before it, idle steps)
&sum{ tend(t); -tstart(t) } <= 0 :- zero(t).

% ------------------------------------------------------------------ conditions
% A required condition is a disjunction (DNF): one disjunct K is chosen; its
% Boolean literals are denials on the state of the position, its comparisons
% become the linear constraints need(L,W,t).
at(initial,t,t).  at(final,t,t).  at(next,t,t+1).
1 { chosen(C,K,W,t) : disj(C,K) } 1 :- require(C,W,t).
:- chosen(C,K,W,t), pos(C,K,F), at(W,t,I), not holds(F,I).
:- chosen(C,K,W,t), neg(C,K,F), at(W,t,I), holds(F,I).
need(L,W,t) :- chosen(C,K,W,t), num(C,K,L).
% a fluent the problem leaves undefined must be assigned before it is read
:- need(L,W,t), coef(L,N,_,_), at(W,t,I), undefined(N,I).
:- need(L,W,t), coef(L,A,_,_), reads(A,N), at(W,t,I), undefined(N,I).

% A linear constraint lin(L,Op,R,S) is  sum{ P/Q*N : coef(L,N,P,Q) } Op R/S  over
% the numeric variables of its position (var_at). The conditions of the sum's
% elements are facts: clingo-lpx gives an element with any other condition an
% auxiliary variable and an extra row in its tableau.
var_at(initial,t,N,v_initial(N,t)) :- numeric(N).
var_at(final,t,N,v_final(N,t)) :- numeric(N).
var_at(next,t,N,v_initial(N,J)) :- numeric(N), J = t+1.
% A derived value aux(K) (a non-linear expression, casplan/encode/derived.py)
% has a variable at each position too; derive(A,X,t) asks the non-linear
% theory to make X equal to its expression over the fluents of X's position
% (t: the part that asks, as an atom is defined in one part only).
var_at(initial,t,A,v_initial(A,t)) :- derived(A).
var_at(final,t,A,v_final(A,t)) :- derived(A).
var_at(next,t,A,v_initial(A,J)) :- derived(A), J = t+1.
derive(A,X,t) :- need(L,W,t), coef(L,A,_,_), derived(A), var_at(W,t,A,X).
&sum{ P/Q*X : coef(L,N,P,Q), var_at(W,t,N,X) } <= R/S :- need(L,W,t), lin(L,le,R,S).
&sum{ P/Q*X : coef(L,N,P,Q), var_at(W,t,N,X) } >= R/S :- need(L,W,t), lin(L,ge,R,S).
&sum{ P/Q*X : coef(L,N,P,Q), var_at(W,t,N,X) } <= R/S :- need(L,W,t), lin(L,eq,R,S).
&sum{ P/Q*X : coef(L,N,P,Q), var_at(W,t,N,X) } >= R/S :- need(L,W,t), lin(L,eq,R,S).

% ------------------------------------------------------------------ planning module
{ occurs(A,t) } :- action(A).
{ occurs(start(D),t) } :- durative(D).

% ------------------------------------------------------------------ durative actions
% The copy of D started at step S is in progress from step S+1 until it ends.
% Copies may overlap where overlaps(D) (elsewhere D's own start condition
% keeps them apart, casplan/encode/overlap.py). At most one copy starts and
% one ends in a step: two would be the same snap action twice, whose effects
% the step would apply once.
inprogr(D,S,t) :- open(D,S,T0), T0 = t-1.
{ ends(D,S,t) } :- inprogr(D,S,t).
occurs(end(D),t) :- ends(D,S,t).
:- overlaps(D), 2 { ends(D,S,t) : inprogr(D,S,t) }.
open(D,t,t) :- occurs(start(D),t).
open(D,S,t) :- inprogr(D,S,t), not ends(D,S,t).
active(D,t) :- inprogr(D,_,t).
% copies(X,t,K): the source X (durative action or process) is active in step t
% with K copies in progress, and its rates count K times; max_copies(D,M):
% at most M at once (each number of copies needs a non-linear context of its
% own, and each further copy allowed widens the search, above all the search
% that proves there is no plan)
copies(X,t,1) :- active(X,t), not overlaps(X).
copies(D,t,K) :- overlaps(D), active(D,t), K = #count{ S : inprogr(D,S,t) }.
:- copies(D,t,K), max_copies(D,M), K > M.
require(C,initial,t) :- inprogr(D,_,t), over_all(D,C).
require(C,final,t) :- inprogr(D,_,t), over_all(D,C).
% the duration: tend(t) - tend(S) (S: the start step, tend(S) its start time)
% compared with an expression over the state in which D started
&sum{ tend(t); -tend(S); P/Q*v_final(N,S) : coef(L,N,P,Q) } <= R/W :- ends(D,S,t), duration(D,L), lin(L,le,R,W).
&sum{ tend(t); -tend(S); P/Q*v_final(N,S) : coef(L,N,P,Q) } >= R/W :- ends(D,S,t), duration(D,L), lin(L,ge,R,W).
&sum{ tend(t); -tend(S); P/Q*v_final(N,S) : coef(L,N,P,Q) } =  R/W :- ends(D,S,t), duration(D,L), lin(L,eq,R,W).
derive(A,v_final(A,S),t) :- ends(D,S,t), duration(D,L), coef(L,A,_,_), derived(A).
:- ends(D,S,t), duration(D,L), coef(L,A,_,_), reads(A,N), undefined(N,S).

% ------------------------------------------------------------------ invariants
require(C,initial,t) :- invariant(C).
require(C,final,t) :- invariant(C).

% ------------------------------------------------------------------ happenings
require(C,final,t) :- occurs(H,t), pre(H,C).
planned(t) :- occurs(A,t), action(A).
planned(t) :- occurs(start(D),t).
planned(t) :- occurs(end(D),t).
planned(t) :- occurs(til(K),t).
% events happen in steps of their own; happenings in different steps are at
% least a separation apart, so that VAL sees them as distinct (its mutex rule)
:- occurs(E,t), event(E), planned(t).
&sum{ tend(t); -tstart(t) } >= P/Q :- planned(t), separation(P,Q), t > 0.
% happenings in one step must not interfere (encode/interference.py): no two
% that are mutex, and on each resource R (an atom or a fluent) with many
% happenings, no two of them with one on side a and the other on side b;
% both(R,H) puts H on both sides
:- occurs(H1,t), occurs(H2,t), mutex(H1,H2).
busy(R,S,t) :- occurs(H,t), side(R,H,S).
busy(R,a,t) :- occurs(H,t), both(R,H).
busy(R,b,t) :- occurs(H,t), both(R,H).
:- occurs(H,t), side(R,H,a), busy(R,b,t).
:- occurs(H,t), side(R,H,b), busy(R,a,t).
crowded(R,t) :- both(R,_), #count{ H : occurs(H,t), both(R,H); H : occurs(H,t), side(R,H,_) } >= 2.
:- occurs(H,t), both(R,H), crowded(R,t).

% Boolean effects (an add wins over a delete) and inertia
holds(F,J) :- occurs(H,t), add(H,F), J = t+1.
holds(F,J) :- holds(F,t), not deleted(F,t), J = t+1.
deleted(F,t) :- occurs(H,t), del(H,F).

% Numeric effects: v_initial(N,t+1) = sum{ P/Q*v_final(M,t) : effect_coef(X,M,P,Q) } + R/S
written(N,t) :- occurs(H,t), effect(H,N,X).
undefined(N,J) :- undefined(N,t), not assigned(N,t), J = t+1.
assigned(N,t) :- occurs(H,t), effect(H,N,X), not effect_coef(X,N,_,_).
:- occurs(H,t), effect(H,_,X), effect_coef(X,N,_,_), undefined(N,t).
:- occurs(H,t), effect(H,_,X), effect_coef(X,A,_,_), reads(A,N), undefined(N,t).
derive(A,v_final(A,t),t) :- occurs(H,t), effect(H,_,X), effect_coef(X,A,_,_), derived(A).
% ?duration in an at-end effect (elapsed(D): the duration of the copy of D
% that ends in step t)
&sum{ v_final(elapsed(D),t); -tend(t); tend(S) } = 0 :- ends(D,S,t), reads_elapsed(D).
&sum{ v_initial(N,J); -v_final(N,t) } = 0 :- numeric(N), not written(N,t), J = t+1.
&sum{ v_initial(N,J); -P/Q*v_final(M,t) : effect_coef(X,M,P,Q) } = R/S :-
    occurs(H,t), effect(H,N,X), effect_const(X,R,S), effect_coef(X,_,_,_), J = t+1.
&sum{ v_initial(N,J) } <= R/S :- occurs(H,t), effect(H,N,X), effect_const(X,R,S), not effect_coef(X,_,_,_), J = t+1.
&sum{ v_initial(N,J) } >= R/S :- occurs(H,t), effect(H,N,X), effect_const(X,R,S), not effect_coef(X,_,_,_), J = t+1.

% Continuous change: each active source S adds its contribution over the step
% (casplan/encode/flows.py says which kind each is); a fluent no active source
% changes keeps its value (ab blocks the default).
% - rate(S,N,P,Q): a constant rate, the contribution is P/Q times the duration;
% - lrate(S,N,L): a rate linear in tracked fluents (estim), K/L in step t;
% - ratio(S,N,M,P,Q): P/Q times S's contribution to M;
% - flow(S,N,X): the integral of the rate along the step's flows, which depends
%   on the context X (the sources flow_in(X,_) are active, flow_out(X,_) are
%   not, flow_copies(X,S1,K) with K copies); inflow(X,t) switches the
%   non-linear theory's constraint for it on (casplan/solve/nonlinear.py).
% The contribution of a source is that of all its copies (copies(S,t,C)).
ab(N,t) :- active(S,t), changes(S,N).
:- ab(N,t), undefined(N,t).
&sum{ v_final(N,t); -v_initial(N,t) } = 0 :- numeric(N), not ab(N,t).
% A fluent whose every source has a constant rate (rate_scale(N,L): L times
% each rate is an integer) changes by its net rate K/L times the duration: one
% constraint per step and net rate instead of one per source, which keeps
% clingo-lpx's tableau small.
net_rate(N,t,K) :- ab(N,t), rate_scale(N,L), K = #sum{ C*P*L/Q,S : copies(S,t,C), rate(S,N,P,Q) }.
&sum{ v_final(N,t); -v_initial(N,t); -K/L*tend(t); K/L*tstart(t) } = 0 :- net_rate(N,t,K), rate_scale(N,L).
&sum{ v_final(N,t); -v_initial(N,t); -v(contrib(N,S),t) : changes(S,N) } = 0 :- ab(N,t), not rate_scale(N,_).
&sum{ v(contrib(N,S),t) } <= 0 :- ab(N,t), changes(S,N), not active(S,t), not rate_scale(N,_).
&sum{ v(contrib(N,S),t) } >= 0 :- ab(N,t), changes(S,N), not active(S,t), not rate_scale(N,_).
&sum{ v(contrib(N,S),t); -C*P/Q*tend(t); C*P/Q*tstart(t) } = 0 :- copies(S,t,C), rate(S,N,P,Q), not rate_scale(N,_).
factor(S,N,t,K) :- active(S,t), lrate(S,N,_),
    K = #sum{ C,const : lrate_const(S,N,C); C*V,M : lrate_coef(S,N,M,C), val(M,t,V) }.
:- active(S,t), lrate_coef(S,N,M,_), undefined(M,t).
&sum{ v(contrib(N,S),t); -C*K/L*tend(t); C*K/L*tstart(t) } = 0 :- factor(S,N,t,K), lrate(S,N,L), copies(S,t,C).
&sum{ v(contrib(N,S),t); -P/Q*v(contrib(M,S),t) } = 0 :- active(S,t), ratio(S,N,M,P,Q).
inflow(X,t) :- flow(S,N,X), active(S,t),
    active(S1,t) : flow_in(X,S1); not active(S0,t) : flow_out(X,S0);
    copies(S2,t,K) : flow_copies(X,S2,K).

% ------------------------------------------------------------------ no empty steps
% A step ends with a happening, or a process starts or stops there.
happened(t) :- planned(t).
happened(t) :- occurs(E,t), event(E).
switched(t) :- active(P,t), process(P), not active(P,T0), T0 = t-1.
switched(t) :- active(P,T0), process(P), not active(P,t), T0 = t-1.
:- not happened(T0), not switched(t), not idle(t), T0 = t-1, t > 0.
% The plan ends with a planned happening, possibly followed at once by events.
settled(t) :- planned(t).
settled(t) :- zero(t), occurs(E,t), event(E), settled(T0), T0 = t-1.
% Where shorter plans are wanted too (fixed mode, horizons growing by more than
% one step), the steps after the end of the plan are idle: no time passes and
% nothing happens in them.
{ idle(t) } :- idle_tail, t > 0.
:- idle(T0), not idle(t), T0 = t-1.
zero(t) :- idle(t).
:- idle(t), occurs(_,t).
settled(t) :- idle(t), settled(T0), T0 = t-1.


% ================================================================== processes(t)
#program processes(t).
% ------------------------------------------------------------------ processes and events
% Must semantics: when the Boolean part of its condition holds, a process is
% active throughout the step, or one of its numeric conditions J is false
% throughout; an event fires at the end of the step, or one of its conditions
% stays false. For linear change, true (false) at both ends of a step means true
% (false) throughout. numcond(X,J,L,Lc): condition J holds, as L at the start
% of a step and as its closure Lc at the end; falsifier(X,J,L,Lc): likewise for
% its negation. (Their bounds are where the validator sees them switch.)
1 { active(P,t) ; is_false(P,J,t) : falsifier(P,J,_,_) } 1 :- process(P), enabled(P,t).
need(L,initial,t) :- active(P,t), process(P), numcond(P,J,L,_), not open_true(P,J,_).
need(Lc,final,t) :- active(P,t), process(P), numcond(P,_,_,Lc).
% Under exact semantics a process runs on the open interval between the ends of
% a step: a strict half-space J (or a strict negation, for is_false) may sit on
% its bound at one end, not at both. It holds closed at both ends, and strictly
% for the sum of the two end values (open_true(X,J,S), open_false(X,J,S): S
% compares that sum with twice the bound); with linear change that is the
% condition throughout the open interval, and at one instant the condition there.
need(Lc,initial,t) :- active(P,t), process(P), numcond(P,J,_,Lc), open_true(P,J,_).
end_sum(S,t) :- active(P,t), process(P), open_true(P,_,S).
need(Lc,initial,t) :- is_false(P,J,t), falsifier(P,J,_,Lc), open_false(P,J,_).
need(Lc,final,t) :- is_false(P,J,t), falsifier(P,J,_,Lc), open_false(P,J,_).
end_sum(S,t) :- is_false(P,J,t), open_false(P,J,S).
&sum{ P/Q*v_initial(N,t) : coef(S,N,P,Q); P/Q*v_final(N,t) : coef(S,N,P,Q) } <= R/W :- end_sum(S,t), lin(S,le,R,W).
&sum{ P/Q*v_initial(N,t) : coef(S,N,P,Q); P/Q*v_final(N,t) : coef(S,N,P,Q) } >= R/W :- end_sum(S,t), lin(S,ge,R,W).
% Along a flow the validator judges a comparison that changes exactly, without
% the slack (casplan/validate/search.py): where a fluent of half-space J moves
% in step t, a process active there holds J at the end of the step without
% the slack, and an event fires where the flow reaches J's bound itself.
moves(X,J,t) :- edge(X,J,L,_), coef(L,N,_,_), ab(N,t), not zero(t).
moves(X,J,t) :- edge(X,J,L,_), coef(L,A,_,_), reads(A,N), ab(N,t), not zero(t).
need(L,final,t) :- active(P,t), process(P), moves(P,J,t), edge(P,J,L,_).
need(L,initial,t) :- is_false(X,J,t), falsifier(X,J,L,_), not stopped(X,t), not open_false(X,J,_).
% The validator judges a condition exactly where it changes along a flow, and
% with its slack at happenings: a process that stays off until the end of the
% step needs its condition false exactly (falsifier_exact(P,J,L)) there, and
% so at the start of a step that begins where the process stopped by itself
% (stopped: no planned happening at that instant). Where the flow carries J
% to its bound (moves), the process switches there: off, J's negation holds
% closed at that end (edge(P,J,_,F)); and one that a flow started (started:
% no happening at that instant) starts where the moving J met its bound.
stopped(P,t) :- process(P), active(P,T0), not active(P,t), not planned(T0), T0 = t-1.
need(L,initial,t) :- is_false(P,J,t), stopped(P,t), falsifier_exact(P,J,L), not open_false(P,J,_),
                     not moves(P,J,T0), T0 = t-1.
need(F,initial,t) :- is_false(P,J,t), stopped(P,t), edge(P,J,_,F), not open_false(P,J,_),
                     moves(P,J,T0), T0 = t-1.
need(L,final,t) :- is_false(P,J,t), process(P), falsifier_exact(P,J,L), not open_false(P,J,_),
                   not moves(P,J,t).
need(F,final,t) :- is_false(P,J,t), process(P), edge(P,J,_,F), not open_false(P,J,_), moves(P,J,t).
started(P,t) :- active(P,t), process(P), not active(P,T0), not happened(T0), T0 = t-1.
need(L,initial,t) :- started(P,t), moves(P,J,T0), edge(P,J,L,_), T0 = t-1.

1 { occurs(E,t) ; is_false(E,J,t) : falsifier(E,J,_,_) } 1 :- event(E), enabled(E,t).
% an event that would start a cascade firing it again at once (casplan/encode/
% cascades.py) makes the plan invalid
:- occurs(E,t), refires(E).
need(L,final,t) :- is_false(E,J,t), event(E), falsifier(E,J,L,_), not moves(E,J,t).
need(L,final,t) :- is_false(E,J,t), event(E), falsifier_exact(E,J,L), moves(E,J,t).
need(Lc,final,t) :- occurs(E,t), event(E), numcond(E,_,_,Lc).
need(L,final,t) :- occurs(E,t), event(E), moves(E,J,t), edge(E,J,L,_).
% an event fires at the first instant its condition holds: either the step has
% no duration (the happenings before made the condition true), or one of its
% conditions is false until the end of the step
1 { zero(t) ; triggered(E,J,t) : falsifier(E,J,_,_) } 1 :- occurs(E,t), event(E).
need(L,initial,t) :- triggered(E,J,t), falsifier(E,J,L,_).
need(F,final,t) :- triggered(E,J,t), edge(E,J,_,F).


% ================================================================== tils(t)
#program tils(t).
% ------------------------------------------------------------------ timed initial literals
{ occurs(til(K),t) } :- pending(K,t).
pending(K,J) :- pending(K,t), not occurs(til(K),t), J = t+1.
&sum{ tend(t) } <= P/Q :- occurs(til(K),t), til(K,P,Q).
&sum{ tend(t) } >= P/Q :- occurs(til(K),t), til(K,P,Q).
&sum{ tend(t) } <= P/Q :- pending(K,t), til(K,P,Q).


% ================================================================== estim(t)
#program estim(t).
% ------------------------------------------------------------------ estim
% Variant estim: discrete fluents changed only by constant amounts are also
% tracked as ASP integers val(N,I,V) (the value times scale(N,D)); a comparison
% on one such fluent, test(L,N,Op,B), is then decided by the ASP search itself.
val(N,J,V) :- val(N,t,V), not written(N,t), J = t+1.
val(N,J,V) :- occurs(H,t), set(H,N,V), J = t+1.
val(N,J,V+C) :- occurs(H,t), change(H,N,C), val(N,t,V), J = t+1.
&sum{ v_initial(N,t) } <= V/D :- val(N,t,V), scale(N,D).
&sum{ v_initial(N,t) } >= V/D :- val(N,t,V), scale(N,D).
:- need(L,W,t), test(L,N,le,B), at(W,t,I), val(N,I,V), V > B.
:- need(L,W,t), test(L,N,ge,B), at(W,t,I), val(N,I,V), V < B.
:- need(L,W,t), test(L,N,eq,B), at(W,t,I), val(N,I,V), V != B.

% ================================================================== heuristics(t)
#program heuristics(t).
% ------------------------------------------------------------------ heur
% Variant heur (with clingo's domain heuristic): try first to start at step 0
% the happenings that every plan needs and that are applicable initially.
#heuristic occurs(H,t) : landmark(H), t = 0. [10,true]

% ------------------------------------------------------------------ eager
% With non-linear change (fact eager; clingo's domain heuristic), happenings
% are tried first: the non-linear theory checks total assignments only, and an
% answer that leaves out a needed happening (a refuel too few) costs a whole
% check, while one with a happening it does not need is mostly still feasible.
#heuristic occurs(start(D),t) : durative(D), eager. [1,true]
% ... but one copy at a time first: an answer that starts a second copy of an
% action already in progress is tried only after those that do not
#heuristic occurs(start(D),t) : overlaps(D), active(D,t), eager. [2,false]
#heuristic occurs(A,t) : action(A), eager. [1,true]

% ================================================================== symmetry(t)
#program symmetry(t).
% ------------------------------------------------------------------ symmetry
% precedes(O1,O2): interchangeable objects; O2 is not used before O1 is.
used(O,t) :- occurs(H,t), mentions(H,O).
used_by(O,t) :- used(O,t).
used_by(O,t) :- used_by(O,T0), T0 = t-1.
:- precedes(O1,O2), used(O2,t), not used_by(O1,t).


% ================================================================== check(t)
#program check(t).
#external query(t).

require(C,next,t) :- query(t), goal(C).
require(C,next,t) :- query(t), invariant(C).
:- query(t), open(D,S,t).
:- query(t), pending(K,J), J = t+1.
:- query(t), not settled(t), not end_by_waiting.
% no event is left to fire after the last happening
1 { final_false(E,J,t) : falsifier(E,J,_,_) } 1 :- query(t), event(E), enabled(E,t+1).
need(L,next,t) :- final_false(E,J,t), falsifier(E,J,L,_).


% ================================================================== expansion(x,i)
#program expansion(x,i).
% The validator found a condition false inside step i, at the instant
% tstart(i) + P/Q * (tend(i) - tstart(i)): the fluents there become numeric
% variables v_at(N,x) and the condition is required on them (paper, section 4).
% checkpoint(x,C,S,P,Q): condition C, whenever its source S (a durative action,
% or `invariant`) applies in step i; checkpoint_must(x,X,P,Q): the numeric
% conditions that the must semantics chose for process or event X in step i
% (true throughout for an active process, false throughout otherwise).
require_at(C,x) :- checkpoint(x,C,S,_,_), active(S,i).
require_at(C,x) :- checkpoint(x,C,invariant,_,_).
1 { chosen_at(C,K,x) : disj(C,K) } 1 :- require_at(C,x).
:- chosen_at(C,K,x), pos(C,K,F), not holds(F,i).
:- chosen_at(C,K,x), neg(C,K,F), holds(F,i).
need_at(L,x) :- chosen_at(C,K,x), num(C,K,L).
need_at(L,x) :- checkpoint_must(x,X,_,_), is_false(X,J,i), falsifier(X,J,L,_).
need_at(L,x) :- checkpoint_must(x,E,_,_), triggered(E,J,i), falsifier(E,J,L,_).
need_at(L,x) :- checkpoint_must(x,P,_,_), active(P,i), process(P), numcond(P,_,L,_).
fraction(x,P,Q) :- checkpoint(x,_,_,P,Q).
fraction(x,P,Q) :- checkpoint_must(x,_,P,Q).
% the value there: the start value plus each active source's contribution up
% to there, P/Q of the whole for a rate constant within the step
watched(N,x) :- need_at(L,x), coef(L,N,_,_), numeric(N).
watched(N,x) :- need_at(L,x), coef(L,A,_,_), reads(A,N).
derive(A,v_at(A,x),x) :- need_at(L,x), coef(L,A,_,_), derived(A).
% (with only constant rates, the value moves linearly from v_initial to v_final)
&sum{ v_at(N,x); -R/Q*v_initial(N,i); -P/Q*v_final(N,i) } = 0 :-
    watched(N,x), rate_scale(N,_), fraction(x,P,Q), R = Q-P.
at_contrib(N,S,x) :- watched(N,x), changes(S,N), active(S,i), not rate_scale(N,_).
at_contrib(M,S,x) :- at_contrib(N,S,x), ratio(S,N,M,_,_).
constant_rate(S,N) :- rate(S,N,_,_).
constant_rate(S,N) :- lrate(S,N,_).
&sum{ v_at(N,x); -v_initial(N,i); -v(contrib(N,S),at(x)) : at_contrib(N,S,x) } = 0 :-
    watched(N,x), not rate_scale(N,_).
&sum{ v(contrib(N,S),at(x)); -P/Q*v(contrib(N,S),i) } = 0 :-
    at_contrib(N,S,x), constant_rate(S,N), fraction(x,P,Q).
&sum{ v(contrib(N,S),at(x)); -P/Q*v(contrib(M,S),at(x)) } = 0 :-
    at_contrib(N,S,x), ratio(S,N,M,P,Q).
inflow_at(X,x,i,P,Q) :- at_contrib(N,S,x), flow(S,N,X), inflow(X,i), fraction(x,P,Q).
&sum{ P/Q*v_at(N,x) : coef(L,N,P,Q) } <= R/S :- need_at(L,x), lin(L,le,R,S).
&sum{ P/Q*v_at(N,x) : coef(L,N,P,Q) } >= R/S :- need_at(L,x), lin(L,ge,R,S).
&sum{ P/Q*v_at(N,x) : coef(L,N,P,Q) } <= R/S :- need_at(L,x), lin(L,eq,R,S).
&sum{ P/Q*v_at(N,x) : coef(L,N,P,Q) } >= R/S :- need_at(L,x), lin(L,eq,R,S).
