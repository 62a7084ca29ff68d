"""Plain dataclasses and enums of the clinic; imports nothing else of clinic_app."""
