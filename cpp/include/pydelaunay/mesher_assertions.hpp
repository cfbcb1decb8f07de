// CGAL's assertions, preconditions and postconditions switched on for the headers included
// after this one: CGAL's mesher (Mesh_2), in refine.cpp only.
//
// Why not -UNDEBUG on refine.cpp: assertions belong to a template's definition, and the
// triangulation's templates (insert, flip, Face::index, ...) are instantiated by every file that
// builds a constrained triangulation. Compiled with assertions in one file and without in the
// others, each inline function has two definitions, and the linker keeps one copy of each
// (which one decides which assertions survive: a one-definition-rule hazard). Instead, every
// file compiles the triangulation the same way, with NDEBUG (refine.cpp includes
// constrained.hpp, and through it the triangulation, first), and the macros are switched on
// here, after it and before the Mesh_2 headers: their templates (Delaunay_mesher_2,
// Refine_edges, Refine_faces, ...) are instantiated in refine.cpp alone, so they have one
// definition, with their assertions. The one triangulation check the mesher's failures go
// through, Face::index's v == V[2], is always compiled in, in every file (CheckedFaceBase in
// constrained.hpp). tests/test_refine.py checks that both kinds surface as CGALError, and
// scripts/check.sh (assertion-scope) that no CGAL header first included after this one is
// included by any other file.
#pragma once

#include <CGAL/assertions.h>

#undef CGAL_NO_ASSERTIONS
#undef CGAL_NO_PRECONDITIONS
#undef CGAL_NO_POSTCONDITIONS

#undef CGAL_ASSERTIONS_ENABLED
#undef CGAL_assertion
#undef CGAL_assertion_msg
#undef CGAL_assertion_code
#undef CGAL_assume
#undef CGAL_assume_code
#undef CGAL_precondition
#undef CGAL_precondition_msg
#undef CGAL_precondition_code
#undef CGAL_postcondition
#undef CGAL_postcondition_msg
#undef CGAL_postcondition_code

// As <CGAL/assertions.h> defines them when assertions are on.
#define CGAL_ASSERTIONS_ENABLED true
#define CGAL_assertion(EX) \
    (CGAL::possibly(EX) ? (static_cast<void>(0)) : ::CGAL::assertion_fail(#EX, __FILE__, __LINE__))
#define CGAL_assertion_msg(EX, MSG) \
    (CGAL::possibly(EX) ? (static_cast<void>(0)) : ::CGAL::assertion_fail(#EX, __FILE__, __LINE__, MSG))
#define CGAL_assertion_code(CODE) CODE
#define CGAL_assume(EX) CGAL_assertion(EX)
#define CGAL_assume_code(CODE) CGAL_assertion_code(CODE)
#define CGAL_precondition(EX) \
    (CGAL::possibly(EX) ? (static_cast<void>(0)) : ::CGAL::precondition_fail(#EX, __FILE__, __LINE__))
#define CGAL_precondition_msg(EX, MSG) \
    (CGAL::possibly(EX) ? (static_cast<void>(0)) : ::CGAL::precondition_fail(#EX, __FILE__, __LINE__, MSG))
#define CGAL_precondition_code(CODE) CODE
#define CGAL_postcondition(EX) \
    (CGAL::possibly(EX) ? (static_cast<void>(0)) : ::CGAL::postcondition_fail(#EX, __FILE__, __LINE__))
#define CGAL_postcondition_msg(EX, MSG) \
    (CGAL::possibly(EX) ? (static_cast<void>(0)) : ::CGAL::postcondition_fail(#EX, __FILE__, __LINE__, MSG))
#define CGAL_postcondition_code(CODE) CODE

// Not include-guarded: defines the triangulation package's macros again, now on, for the
// headers that follow.
#include <CGAL/triangulation_assertions.h>
