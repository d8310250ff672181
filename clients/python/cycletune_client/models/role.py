from enum import StrEnum


class Role(StrEnum):
    ADMIN = "admin"
    ENGINEER = "engineer"
    GATEWAY = "gateway"
    VIEWER = "viewer"

    def __str__(self) -> str:
        return str(self.value)
