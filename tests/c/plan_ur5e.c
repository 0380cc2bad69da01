/* A C host of tangent's ABI (run by tests/ffi.rs): plans the bundled UR5e
 * move around the post, samples it at 1 kHz into its own buffer, queries
 * it at one instant, solves a bare problem, and checks that bad input is a
 * status with a message, never a crash. Prints `key value` lines that the
 * Rust test compares with the Rust API; exits nonzero on a failed check. */

#include "tangent.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

#define CHECK(cond)                                                              \
    do {                                                                         \
        if (!(cond)) {                                                           \
            fprintf(stderr, "check failed at line %d: %s (last error: %s)\n",   \
                    __LINE__, #cond, tangent_last_error_message());              \
            failures++;                                                          \
        }                                                                        \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s PLAN.json\n", argv[0]);
        return 2;
    }
    CHECK(tangent_abi_version() == TANGENT_ABI_VERSION);
    printf("version %s\n", tangent_version());

    /* The planner from the plan file, and the file's own move. */
    TangentPlanner *planner = NULL;
    CHECK(tangent_planner_from_plan_file(argv[1], &planner) == TANGENT_STATUS_OK);
    size_t dof = 0;
    CHECK(tangent_planner_dof(planner, &dof) == TANGENT_STATUS_OK);
    CHECK(dof == 6);
    TangentPlan *plan = NULL;
    CHECK(tangent_plan_json(planner, NULL, &plan) == TANGENT_STATUS_OK);
    TangentPlanStatus status;
    CHECK(tangent_plan_status(plan, &status) == TANGENT_STATUS_OK);
    CHECK(status == TANGENT_PLAN_STATUS_OK);
    double T = 0.0;
    CHECK(tangent_plan_duration(plan, &T) == TANGENT_STATUS_OK);
    printf("plan_T %.17g\n", T);

    /* Sample at 1 kHz: ask for the size, then fill our own buffer. */
    size_t rows = 0;
    CHECK(tangent_plan_sample(plan, 1000.0, NULL, 0, &rows) == TANGENT_STATUS_BUFFER_TOO_SMALL);
    size_t width = 10 + 3 * dof;
    double *buf = malloc(rows * width * sizeof(double));
    size_t written = 0;
    CHECK(tangent_plan_sample(plan, 1000.0, buf, rows, &written) == TANGENT_STATUS_OK);
    CHECK(written == rows);
    printf("plan_rows %zu\n", rows);
    const double *last = buf + (rows - 1) * width;
    const double goal[3] = {0.414, -0.268, 0.413};
    for (int k = 0; k < 3; k++) {
        CHECK(fabs(last[1 + k] - goal[k]) < 1e-9);
        CHECK(fabs(last[4 + k]) < 1e-9);
    }
    CHECK(fabs(last[0] - T) < 1e-15);
    size_t mid = rows / 2;
    const double *row = buf + mid * width;
    printf("plan_row %zu", mid);
    for (size_t k = 0; k < width; k++) printf(" %.17g", row[k]);
    printf("\n");

    /* One instant: the same as the sample row at that time. */
    TangentTip tip;
    double q[6], qd[6], qdd[6];
    CHECK(tangent_plan_at(plan, row[0], &tip, q, qd, qdd) == TANGENT_STATUS_OK);
    for (int k = 0; k < 3; k++) CHECK(tip.position[k] == row[1 + k]);
    for (size_t j = 0; j < dof; j++) CHECK(q[j] == row[10 + j] && qdd[j] == row[10 + 2 * dof + j]);

    /* The README's UR5e move as a plain struct, re-timed, no detour. */
    const double q0[6] = {0.3, -1.6, 1.8, -1.8, -1.57, 0.0};
    TangentMove move;
    memset(&move, 0, sizeof move);
    move.q0 = q0;
    move.dof = 6;
    move.goal[0] = 0.3; move.goal[1] = 0.4; move.goal[2] = 0.4;
    move.rbar = 0.0; /* the largest within the limits */
    move.timing = TANGENT_TIMING_OPTIMAL;
    move.orientation_mode = TANGENT_ORIENTATION_HOLD;
    move.rate_hz = 1000.0;
    move.search = 0;
    TangentPlan *open_move = NULL;
    CHECK(tangent_plan_move(planner, &move, &open_move) == TANGENT_STATUS_OK);
    double T_move = 0.0;
    CHECK(tangent_plan_duration(open_move, &T_move) == TANGENT_STATUS_OK);
    printf("move_T %.17g\n", T_move);
    move.timing = 7;
    TangentPlan *bad_plan = NULL;
    CHECK(tangent_plan_move(planner, &move, &bad_plan) == TANGENT_STATUS_INVALID_ARGUMENT);
    CHECK(bad_plan == NULL);
    CHECK(strstr(tangent_last_error_message(), "timing") != NULL);
    move.timing = TANGENT_TIMING_OPTIMAL;
    move.dof = 5;
    CHECK(tangent_plan_move(planner, &move, &bad_plan) == TANGENT_STATUS_INVALID_ARGUMENT);

    /* A bare problem: the paper's 2-D example. */
    const double w0[2] = {15.0, 10.0}, z0[2] = {-1.0, 4.0};
    TangentSolution *sol = NULL;
    CHECK(tangent_solve(w0, z0, 2, 1.0, &sol) == TANGENT_STATUS_OK);
    double Ts = 0.0;
    CHECK(tangent_solution_duration(sol, &Ts) == TANGENT_STATUS_OK);
    printf("solve_T %.17g\n", Ts);
    double p[2], v[2], a[2];
    CHECK(tangent_solution_state(sol, 0.0, p, v, a) == TANGENT_STATUS_OK);
    CHECK(fabs(p[0] - 15.0) < 1e-9 && fabs(v[1] - 4.0) < 1e-9);
    CHECK(fabs(sqrt(a[0] * a[0] + a[1] * a[1]) - 1.0) < 1e-12);
    size_t srows = 0;
    CHECK(tangent_solution_sample(sol, 100.0, NULL, 0, &srows) == TANGENT_STATUS_BUFFER_TOO_SMALL);
    double *sbuf = malloc(srows * 7 * sizeof(double));
    CHECK(tangent_solution_sample(sol, 100.0, sbuf, srows, &srows) == TANGENT_STATUS_OK);
    CHECK(fabs(sbuf[(srows - 1) * 7 + 1]) < 1e-9); /* at the goal */
    free(sbuf);

    /* Bad input: statuses with messages, never a crash. */
    TangentSolution *none = NULL;
    CHECK(tangent_solve(w0, z0, 2, -1.0, &none) == TANGENT_STATUS_INVALID_INPUT);
    CHECK(none == NULL);
    CHECK(strlen(tangent_last_error_message()) > 0);
    CHECK(tangent_solve(w0, z0, 4, 1.0, &none) == TANGENT_STATUS_INVALID_ARGUMENT);
    CHECK(tangent_solve(NULL, z0, 2, 1.0, &none) == TANGENT_STATUS_NULL_POINTER);
    const double nan2[2] = {NAN, 1.0};
    CHECK(tangent_solve(nan2, z0, 2, 1.0, &none) == TANGENT_STATUS_INVALID_INPUT);
    CHECK(tangent_plan_duration(NULL, &T) == TANGENT_STATUS_NULL_POINTER);
    CHECK(tangent_plan_duration((const TangentPlan *)sol, &T) == TANGENT_STATUS_INVALID_HANDLE);
    CHECK(tangent_plan_sample(plan, -5.0, buf, rows, &written) == TANGENT_STATUS_INVALID_ARGUMENT);
    CHECK(tangent_plan_at(plan, NAN, &tip, q, qd, qdd) == TANGENT_STATUS_INVALID_ARGUMENT);
    TangentPlan *p2 = NULL;
    CHECK(tangent_plan_json(planner, "{\"goal\": ", &p2) == TANGENT_STATUS_INVALID_INPUT);
    CHECK(tangent_plan_json(planner, "{\"robot\": \"x.urdf\"}", &p2) == TANGENT_STATUS_INVALID_INPUT);
    CHECK(strstr(tangent_last_error_message(), "robot") != NULL);
    TangentPlanner *p3 = NULL;
    CHECK(tangent_planner_from_plan_file("/no/such/plan.json", &p3) == TANGENT_STATUS_INVALID_INPUT);
    CHECK(tangent_planner_from_plan_json("{\"robot\": \"/no/such.urdf\", \"start\": {\"q\": [0]}, "
                                         "\"goal\": {\"position\": [0, 0, 0]}}",
                                         NULL, &p3) == TANGENT_STATUS_INVALID_INPUT);
    CHECK(p3 == NULL);
    /* A move that cannot be made is a plan with a status, not a failure. */
    CHECK(tangent_plan_json(planner, "{\"goal\": {\"position\": [3, 0, 0.4]}, \"search\": {\"enabled\": false}}",
                            &p2) == TANGENT_STATUS_OK);
    CHECK(tangent_plan_status(p2, &status) == TANGENT_STATUS_OK);
    CHECK(status == TANGENT_PLAN_STATUS_UNREACHABLE);
    char reason[512];
    size_t len = 0;
    CHECK(tangent_plan_reason(p2, reason, sizeof reason, &len) == TANGENT_STATUS_OK);
    CHECK(len > 0 && strlen(reason) == len);
    CHECK(tangent_plan_free(p2) == TANGENT_STATUS_OK);

    /* Free everything; freeing twice is an error, not a crash. */
    free(buf);
    CHECK(tangent_plan_free(plan) == TANGENT_STATUS_OK);
    CHECK(tangent_plan_free(plan) == TANGENT_STATUS_INVALID_HANDLE);
    CHECK(tangent_plan_free(open_move) == TANGENT_STATUS_OK);
    CHECK(tangent_solution_free(sol) == TANGENT_STATUS_OK);
    CHECK(tangent_planner_free(planner) == TANGENT_STATUS_OK);
    CHECK(tangent_planner_free(NULL) == TANGENT_STATUS_OK);
    printf("failures %d\n", failures);
    return failures == 0 ? 0 : 1;
}
