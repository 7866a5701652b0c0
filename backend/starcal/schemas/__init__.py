"""Request and response bodies of the API, by resource (no fastapi, db or api import here:
the services build them too). Inputs are strict: unknown fields, NaN and Infinity refused."""

from ..ranges import MAX_ID  # noqa: F401
from .accounts import (  # noqa: F401
    ApiKeyCreate,
    ApiKeyCreated,
    ApiKeyOut,
    KeyScope,
    PasswordChange,
    TokenOut,
    UserCreate,
    UserOut,
    UserPatch,
)
from .common import (  # noqa: F401
    HealthOut,
    InstrumentKind,
    Method,
    Name,
    Out,
    Role,
    Status,
    Strict,
    text_problem,
)
from .registers import (  # noqa: F401
    INSTRUMENT_LIMIT_FIELDS,
    ArcsecLimit,
    BasePointCreate,
    BasePointOut,
    BasePointPatch,
    CampaignCreate,
    CampaignOut,
    CampaignPatch,
    CatalogImport,
    CatalogOut,
    CatalogPatch,
    EopUploadIn,
    EopUploadOut,
    InstrumentIn,
    InstrumentLimits,
    InstrumentOut,
    InstrumentPatch,
    RuleSetOut,
    SiteCreate,
    SiteOut,
    SitePatch,
    StarOut,
    both_or_neither_deflection,
)
from .sessions import (  # noqa: F401
    AuditOut,
    ExclusionIn,
    ReduceIn,
    ReductionHistoryItem,
    ReductionOut,
    SessionCreate,
    SessionOut,
    SessionPatch,
    SightingOut,
)
