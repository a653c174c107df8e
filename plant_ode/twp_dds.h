/* twp_dds: the plant's DDS endpoints: ChassisState and PlantTruth writers
 * (simulated time as source timestamp) and the ActuatorCommand reader, all
 * made through tw_endpoint_create (idl/tw_qos.h). */
#ifndef TWP_DDS_H
#define TWP_DDS_H

#include <stddef.h>

#include "tiltwin.h"
#include "tw_dds.h"

typedef struct twp_dds twp_dds;

/* Joins the domain of opts and creates the endpoints. Returns 0, or
 * TWB_EDDS / TWB_ENOMEM with a one-line reason in err. */
int twp_dds_open(const tw_dds_opts *opts, twp_dds **out, char *err, size_t errlen);

/* Lets the last best-effort samples (the disposes) reach the readers for
 * 100 ms, then deletes the participant and everything in it. NULL is fine. */
void twp_dds_close(twp_dds *d);

/* Writes a sample with source timestamp t_ns of the sample. Returns 0 or
 * TWB_EDDS. */
int twp_dds_write_state(twp_dds *d, const tiltwin_ChassisState *st);
int twp_dds_write_truth(twp_dds *d, const tiltwin_PlantTruth *tr);

/* Disposes the vehicle's ChassisState and PlantTruth instances: it has
 * finished (end of its run or tipped over), so readers see it leave.
 * Returns 0 or TWB_EDDS. */
int twp_dds_dispose(twp_dds *d, uint32_t vehicle_id);

/* Takes one received command into *cmd: 1 when one was taken, 0 when none
 * is waiting, or TWB_EDDS with a one-line reason in err. */
int twp_dds_take_command(twp_dds *d, tiltwin_ActuatorCommand *cmd, char *err, size_t errlen);

#endif
