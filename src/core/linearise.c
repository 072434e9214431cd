/* placeholder, replaced by the engine */
#include "core/result.h"
int eom_linearise(eom_system *sys, eom_result **out)
{
    if (out)
        *out = NULL;
    return eomi_error(sys, EOM_ERR_UNSUPPORTED, "not yet");
}
