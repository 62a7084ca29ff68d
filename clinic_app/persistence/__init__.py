"""clinic_app.persistence"""
