"""Runtime settings (pydantic-settings, environment prefix ``STARCAL_``)."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict


class Settings(BaseSettings):
    """Every setting can be given as ``STARCAL_<NAME>`` in the environment or a ``.env`` file."""

    model_config = SettingsConfigDict(env_prefix="STARCAL_", env_file=".env", extra="ignore")

    data_dir: Path = Field(
        default=Path("starcal-data"),
        description="Local data directory: SQLite database, user EOP files, logs.",
    )
    database_url: str | None = Field(
        default=None,
        description="SQLAlchemy URL; default is SQLite in data_dir (starcal.sqlite3).",
    )
    host: str = "127.0.0.1"
    port: int = 8000
    secret_key: str | None = Field(
        default=None, description="JWT signing key; generated and kept in data_dir if unset."
    )
    admin_password: str | None = Field(
        default=None, description="Password of the `admin` user created on first start."
    )
    token_ttl_s: int = 12 * 3600
    catalog_max_mag: float = Field(
        default=6.5, description="Faintest Hipparcos Hp magnitude loaded into the default catalog."
    )
    max_body_bytes: int = 5 * 1024 * 1024
    login_free_failures_per_user: int = Field(
        default=5, ge=1, description="Failed sign-ins per username before back-off starts.")
    login_free_failures_per_client: int = Field(
        default=20, ge=1, description="Failed sign-ins per client address before back-off starts.")
    login_max_backoff_s: float = Field(
        default=900.0, gt=0, description="Longest wait imposed after repeated failed sign-ins, s.")
    login_concurrency: int = Field(
        default=2, ge=1, description="Password verifications run at once (argon2 is CPU-bound).")
    login_queue_max: int = Field(
        default=64, ge=1, description="Sign-ins waiting at once; more are refused (429).")
    forwarded_allow_ips: str = Field(
        default="", description="Proxy addresses whose X-Forwarded-For / -Proto are trusted "
        "(comma-separated, as uvicorn's --forwarded-allow-ips); default: none.")
    log_format: str = Field(default="text", description="Log records as `text` or `json` (one a line).")
    log_level: str = Field(default="info", description="debug, info, warning or error.")
    warm_history_on_start: bool = Field(
        default=True,
        description="Read the history summaries in the background at start-up, so the "
        "review dashboard's first query is fast.",
    )
    frontend_dir: Path | None = Field(
        default=None, description="Directory served at /; default is the frontend shipped with StarCal."
    )

    @field_validator("data_dir")
    @classmethod
    def _expand(cls, value: Path) -> Path:
        return value.expanduser()

    @property
    def effective_database_url(self) -> str:
        if self.database_url:
            return self.database_url
        return f"sqlite:///{(self.data_dir / 'starcal.sqlite3').resolve()}"

    @property
    def eop_dir(self) -> Path:
        """Where `starcal eop load` installs user IERS files."""
        return self.data_dir / "eop"


@lru_cache
def get_settings() -> Settings:
    return Settings()
